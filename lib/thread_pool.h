// The one thread pool of sailtraj: a fixed number of worker threads taking jobs from one queue
// in the order they were submitted (first in, first out). Each job's result, or the exception
// it threw, comes back through the std::future Submit returns, so results are collected in a
// deterministic order (the caller's) whatever the thread count. Cancel() drops the jobs not
// yet started: their futures throw JobCancelled. Used by the batch runner, the LOSL map and
// the same-problem keys (a utility like text_file.h: no physics).
#pragma once

#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

namespace sailtraj {

// What the future of a job that never ran (Cancel) throws.
struct JobCancelled : std::runtime_error {
  JobCancelled() : std::runtime_error("job cancelled before it started") {}
};

class ThreadPool {
 public:
  // `threads` workers (std::invalid_argument naming the value when < 1).
  explicit ThreadPool(int threads);
  // Runs the jobs still queued (unless cancelled), then joins the workers.
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()); }

  // Queues f(); its value or exception arrives through the future. After Cancel() the job is
  // not run (the future throws JobCancelled).
  template <typename F>
  auto Submit(F f) -> std::future<std::invoke_result_t<F&>> {
    using R = std::invoke_result_t<F&>;
    auto promise = std::make_shared<std::promise<R>>();
    std::future<R> future = promise->get_future();
    Enqueue([promise, f = std::move(f)](bool cancelled) mutable {
      if (cancelled) {
        promise->set_exception(std::make_exception_ptr(JobCancelled()));
        return;
      }
      try {
        if constexpr (std::is_void_v<R>) {
          f();
          promise->set_value();
        } else {
          promise->set_value(f());
        }
      } catch (...) {
        promise->set_exception(std::current_exception());
      }
    });
    return future;
  }

  // Drops every job not yet started (their futures throw JobCancelled) and refuses new ones
  // the same way; the jobs running finish.
  void Cancel();
  bool cancelled() const;

 private:
  using Job = std::function<void(bool cancelled)>;
  void Enqueue(Job job);
  void Work();

  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Job> queue_;
  bool stopping_ = false, cancelled_ = false;
  std::vector<std::thread> workers_;
};

// Runs job(i) for i = 0 .. count - 1 on min(threads, count) workers, dispatched in index order.
// Waits for every job, then rethrows the exception of the lowest index that threw (the others
// are dropped), so no job outlives the call. `threads` < 1 is std::invalid_argument.
void ParallelFor(int count, int threads, const std::function<void(int index)>& job);

}  // namespace sailtraj
