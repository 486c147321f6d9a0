// The batch runner records every job exactly once, survives a SIGKILL mid-batch (resume loses
// and duplicates nothing), discards a torn last line, and records a job that throws.
#include "sailtraj/scenarios/study/batch_runner.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <thread>

namespace sailtraj {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          (name + "." + std::to_string(::getpid()) + ".jsonl"))
      .string();
}

std::map<int, int> CountIds(const std::string& path) {
  std::map<int, int> count;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) ++count[nlohmann::json::parse(line).at("id").get<int>()];
  return count;
}

TEST(BatchRunner, RecordsEveryJobOnceWithItsResult) {
  const std::string path = TempPath("batch_all");
  BatchOptions opt;
  opt.jobs = 2;
  const BatchSummary s = RunBatch(
      25,
      [](int id) {
        return nlohmann::json{{"square", id * id}};
      },
      path, opt);
  EXPECT_EQ(s.ran, 25);
  EXPECT_EQ(s.skipped, 0);
  const auto count = CountIds(path);
  ASSERT_EQ(count.size(), 25u);
  for (const auto& [id, n] : count) EXPECT_EQ(n, 1) << "id " << id;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    const auto rec = nlohmann::json::parse(line);
    EXPECT_EQ(rec["square"].get<int>(), rec["id"].get<int>() * rec["id"].get<int>());
    EXPECT_GE(rec["wall_s"].get<double>(), 0.0);
  }
  std::filesystem::remove(path);
}

TEST(BatchRunner, ResumeAfterSigkillLosesAndDuplicatesNothing) {
  const std::string path = TempPath("batch_kill");
  std::filesystem::remove(path);
  const int kJobs = 40;
  auto slow_job = [](int id) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return nlohmann::json{{"value", id + 1000}};
  };
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    BatchOptions opt;
    opt.jobs = 2;
    RunBatch(kJobs, slow_job, path, opt);
    ::_exit(0);
  }
  // Let the child finish some jobs, then kill it without warning.
  for (int i = 0; i < 200 && RecordedIds(path).size() < 6; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ::kill(child, SIGKILL);
  int status = 0;
  ::waitpid(child, &status, 0);
  const size_t before = RecordedIds(path).size();
  ASSERT_GE(before, 1u);
  ASSERT_LT(before, static_cast<size_t>(kJobs)) << "the child finished before it was killed";

  BatchOptions opt;
  opt.jobs = 2;
  opt.resume = true;
  const BatchSummary s = RunBatch(kJobs, slow_job, path, opt);
  EXPECT_EQ(s.skipped, static_cast<int>(before));
  EXPECT_EQ(s.ran, kJobs - static_cast<int>(before));
  const auto count = CountIds(path);
  ASSERT_EQ(count.size(), static_cast<size_t>(kJobs));
  for (const auto& [id, n] : count) EXPECT_EQ(n, 1) << "id " << id << " recorded " << n << " times";
  std::filesystem::remove(path);
}

TEST(BatchRunner, TornLastLineIsDiscardedAndRerun) {
  const std::string path = TempPath("batch_torn");
  {
    std::ofstream out(path);
    out << R"({"id":0,"value":1})"
        << "\n"
        << R"({"id":1,"value":2})"
        << "\n"
        << R"({"id":2,"va)";
  }
  EXPECT_EQ(RecordedIds(path), (std::set<int>{0, 1}));
  BatchOptions opt;
  opt.jobs = 1;
  opt.resume = true;
  const BatchSummary s = RunBatch(
      4,
      [](int) {
        return nlohmann::json{{"value", 0}};
      },
      path, opt);
  EXPECT_EQ(s.skipped, 2);
  EXPECT_EQ(s.ran, 2);
  const auto count = CountIds(path);  // parses every line: throws if a torn one were left
  EXPECT_EQ(count.size(), 4u);
  std::filesystem::remove(path);
}

TEST(BatchRunner, AJobThatThrowsIsRecordedWithItsReason) {
  const std::string path = TempPath("batch_throw");
  BatchOptions opt;
  const BatchSummary s = RunBatch(
      3,
      [](int id) -> nlohmann::json {
        if (id == 1) throw std::runtime_error("guess 1 diverged");
        return {{"stage", "heo"}};
      },
      path, opt);
  EXPECT_EQ(s.failed, 1);
  std::ifstream in(path);
  std::string line;
  bool seen = false;
  while (std::getline(in, line)) {
    const auto rec = nlohmann::json::parse(line);
    if (rec["id"] == 1) {
      seen = true;
      EXPECT_EQ(rec["stage"], "error");
      EXPECT_EQ(rec["reason"], "guess 1 diverged");
    }
  }
  EXPECT_TRUE(seen);
  std::filesystem::remove(path);
}

TEST(BatchRunner, InvalidJobCountIsRejectedByName) {
  BatchOptions opt;
  opt.jobs = 0;
  try {
    RunBatch(
        1, [](int) { return nlohmann::json::object(); }, TempPath("x"), opt);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("jobs"), std::string::npos);
  }
}

TEST(BatchRunner, TheSummaryHasTheSharedResultShape) {
  static_assert(ResultShape<BatchSummary>);
  const std::string path = ::testing::TempDir() + "batch_shape.jsonl";
  BatchOptions opt;
  opt.jobs = 2;
  const BatchSummary s = RunBatch(
      4,
      [](int id) -> nlohmann::json {
        if (id == 2) throw std::runtime_error("job 2");
        return {{"x", id}};
      },
      path, opt);
  EXPECT_EQ(s.status, Status::kFailed);
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.failed, 1);
  EXPECT_NE(s.message.find("1 of 4 jobs threw"), std::string::npos) << s.message;
  EXPECT_GE(s.wall_s, 0.0);
  const BatchSummary fine = RunBatch(
      3,
      [](int id) -> nlohmann::json {
        return {{"x", id}};
      },
      path, opt);
  EXPECT_TRUE(fine.ok());
  EXPECT_TRUE(fine.message.empty());
}

}  // namespace
}  // namespace sailtraj
