#include "sailtraj/scenarios/study/batch_runner.h"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "sailtraj/lib/thread_pool.h"

namespace sailtraj {

std::set<int> RecordedIds(const std::string& path) {
  std::set<int> ids;
  std::ifstream in(path, std::ios::binary);
  if (!in) return ids;
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();
  std::string kept;
  size_t pos = 0;
  bool torn = false;
  while (pos < text.size()) {
    const size_t nl = text.find('\n', pos);
    if (nl == std::string::npos) {  // no newline: the writer died mid-line
      torn = true;
      break;
    }
    const std::string line = text.substr(pos, nl - pos);
    pos = nl + 1;
    const nlohmann::json rec = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (rec.is_object() && rec.contains("id") && rec["id"].is_number_integer()) {
      ids.insert(rec["id"].get<int>());
      kept += line + '\n';
    } else {
      torn = true;  // a garbled complete line is dropped as well
    }
  }
  if (torn) {
    const std::string tmp = path + ".tmp";
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      out << kept;
      if (!out) throw std::runtime_error("cannot rewrite '" + path + "'");
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      throw std::runtime_error("cannot rewrite '" + path + "'");
  }
  return ids;
}

BatchSummary RunBatch(int count, const BatchJob& job, const std::string& results_path,
                      const BatchOptions& options,
                      const std::function<void(const BatchProgress&)>& progress) {
  if (count < 0) throw std::invalid_argument("count: value " + std::to_string(count) + " < 0");
  std::vector<int> ids(count);
  for (int id = 0; id < count; ++id) ids[id] = id;
  return RunBatch(ids, job, results_path, options, progress);
}

BatchSummary RunBatch(const std::vector<int>& ids, const BatchJob& job,
                      const std::string& results_path, const BatchOptions& options,
                      const std::function<void(const BatchProgress&)>& progress) {
  const int count = static_cast<int>(ids.size());
  if (options.jobs < 1)
    throw std::invalid_argument("jobs: value " + std::to_string(options.jobs) +
                                " must be at least 1");
  const auto start = std::chrono::steady_clock::now();
  std::set<int> done_before;
  if (options.resume) {
    done_before = RecordedIds(results_path);
  } else {
    std::ofstream trunc(results_path, std::ios::trunc);
    if (!trunc) throw std::invalid_argument("out: cannot write '" + results_path + "'");
  }
  std::vector<int> todo;
  for (int id : ids)
    if (!done_before.count(id)) todo.push_back(id);

  // One O_APPEND descriptor; each record is written with a single write() of the whole line
  // and fsync'ed, so a crash leaves either the full line or a torn tail RecordedIds drops.
  const int fd = ::open(results_path.c_str(), O_WRONLY | O_APPEND | O_CREAT, 0644);
  if (fd < 0) throw std::invalid_argument("out: cannot append to '" + results_path + "'");

  BatchSummary summary;
  summary.skipped = static_cast<int>(
      todo.size() < static_cast<size_t>(count) ? count - static_cast<int>(todo.size()) : 0);
  std::mutex mu;
  int finished = 0;
  bool write_failed = false;
  // One job of the pool per id, started in the order of `todo` (SharedDesigns relies on it).
  auto run_one = [&](int id) {
    const auto t0 = std::chrono::steady_clock::now();
    nlohmann::json rec;
    bool threw = false;
    try {
      rec = job(id);
      if (!rec.is_object()) rec = nlohmann::json{{"result", rec}};
    } catch (const std::exception& e) {
      rec = nlohmann::json{{"stage", "error"}, {"reason", e.what()}};
      threw = true;
    }
    rec["id"] = id;
    rec["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::string line = rec.dump() + "\n";
    std::lock_guard<std::mutex> lock(mu);
    const ssize_t w = ::write(fd, line.data(), line.size());
    if (w != static_cast<ssize_t>(line.size())) write_failed = true;
    ::fsync(fd);
    ++finished;
    ++summary.ran;
    if (threw) ++summary.failed;
    if (progress) {
      BatchProgress p;
      p.id = id;
      p.done = finished;
      p.total = static_cast<int>(todo.size());
      p.skipped = summary.skipped;
      p.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      progress(p);
    }
  };
  try {
    ParallelFor(static_cast<int>(todo.size()), options.jobs,
                [&](int k) { run_one(todo[static_cast<size_t>(k)]); });
  } catch (...) {  // a progress callback that threw: the file is closed all the same
    ::close(fd);
    throw;
  }
  ::close(fd);
  if (write_failed) throw std::runtime_error("writing '" + results_path + "' failed (disk full?)");
  summary.status = summary.failed == 0 ? Status::kOk : Status::kFailed;
  if (summary.failed > 0)
    summary.message = std::to_string(summary.failed) + " of " + std::to_string(summary.ran) +
                      " jobs threw (their records have stage \"error\")";
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace sailtraj
