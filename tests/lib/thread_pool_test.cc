// Tests of lib/thread_pool.h: results come back in submission order whatever the thread
// count, jobs start first in, first out, a job's exception reaches its future, Cancel() drops
// the queued jobs, and ParallelFor waits for every job before rethrowing. Run under
// ThreadSanitizer by tools/run_sanitizers.sh.
#include "sailtraj/lib/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <numeric>
#include <string>
#include <vector>

namespace sailtraj {
namespace {

TEST(ThreadPool, RefusesFewerThanOneThread) {
  EXPECT_THROW(ThreadPool(0), std::invalid_argument);
  EXPECT_THROW(ParallelFor(3, 0, [](int) {}), std::invalid_argument);
}

TEST(ThreadPool, ResultsComeBackInSubmissionOrderOnAnyThreadCount) {
  for (int threads : {1, 2, 3, 8}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.size(), threads);
    std::vector<std::future<long>> results;
    for (int i = 0; i < 200; ++i)
      results.push_back(pool.Submit([i] {
        long s = 0;
        for (int k = 0; k <= i * 100; ++k) s += k % 7;
        return s + i;
      }));
    for (int i = 0; i < 200; ++i) {
      long s = 0;
      for (int k = 0; k <= i * 100; ++k) s += k % 7;
      EXPECT_EQ(results[i].get(), s + i) << threads << " threads, job " << i;
    }
  }
}

TEST(ThreadPool, OneWorkerRunsJobsFirstInFirstOut) {
  std::vector<int> order;
  {
    ThreadPool pool(1);
    for (int i = 0; i < 50; ++i) pool.Submit([&order, i] { order.push_back(i); });
  }  // the destructor runs the queue and joins
  std::vector<int> expected(50);
  std::iota(expected.begin(), expected.end(), 0);
  EXPECT_EQ(order, expected);
}

TEST(ThreadPool, AJobsExceptionReachesItsFutureAndTheOthersRun) {
  ThreadPool pool(2);
  auto bad = pool.Submit([]() -> int { throw std::runtime_error("job 1 failed"); });
  auto good = pool.Submit([] { return 7; });
  try {
    bad.get();
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "job 1 failed");
  }
  EXPECT_EQ(good.get(), 7);
}

TEST(ThreadPool, CancelDropsTheQueuedJobsAndLetsTheRunningOneFinish) {
  ThreadPool pool(1);
  std::mutex gate;
  std::unique_lock<std::mutex> hold(gate);
  std::atomic<bool> started{false};
  auto running = pool.Submit([&] {
    started = true;
    std::lock_guard<std::mutex> wait_for_gate(gate);
    return 1;
  });
  std::atomic<int> ran{0};
  std::vector<std::future<void>> queued;
  for (int i = 0; i < 10; ++i) queued.push_back(pool.Submit([&ran] { ++ran; }));
  while (!started) std::this_thread::yield();
  pool.Cancel();
  EXPECT_TRUE(pool.cancelled());
  hold.unlock();
  EXPECT_EQ(running.get(), 1);
  for (auto& f : queued) EXPECT_THROW(f.get(), JobCancelled);
  EXPECT_THROW(pool.Submit([] { return 0; }).get(), JobCancelled);
  EXPECT_EQ(ran.load(), 0);
}

TEST(ThreadPool, ParallelForCoversEveryIndexOnce) {
  for (int threads : {1, 2, 5}) {
    std::vector<int> hits(97, 0);
    ParallelFor(97, threads, [&hits](int i) { ++hits[i]; });
    EXPECT_EQ(hits, std::vector<int>(97, 1)) << threads << " threads";
  }
  ParallelFor(0, 2, [](int) { FAIL() << "no index to run"; });
}

TEST(ThreadPool, ParallelForWaitsForEveryJobThenRethrowsTheLowestIndex) {
  std::atomic<int> finished{0};
  try {
    ParallelFor(20, 3, [&finished](int i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(i % 3));
      ++finished;
      if (i == 4 || i == 11) throw std::runtime_error("index " + std::to_string(i));
    });
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "index 4");
  }
  EXPECT_EQ(finished.load(), 20);
}

}  // namespace
}  // namespace sailtraj
