#include "sailtraj/lib/thread_pool.h"

#include <algorithm>
#include <string>

namespace sailtraj {

ThreadPool::ThreadPool(int threads) {
  if (threads < 1)
    throw std::invalid_argument("threads: value " + std::to_string(threads) +
                                " must be at least 1");
  workers_.reserve(threads);
  for (int i = 0; i < threads; ++i) workers_.emplace_back([this] { Work(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stopping_ = true;
  }
  cv_.notify_all();
  for (std::thread& t : workers_) t.join();
}

void ThreadPool::Enqueue(Job job) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (!cancelled_) {
      queue_.push_back(std::move(job));
      cv_.notify_one();
      return;
    }
  }
  job(/*cancelled=*/true);
}

void ThreadPool::Cancel() {
  std::deque<Job> dropped;
  {
    std::lock_guard<std::mutex> lock(mu_);
    cancelled_ = true;
    dropped.swap(queue_);
  }
  for (Job& job : dropped) job(/*cancelled=*/true);
}

bool ThreadPool::cancelled() const {
  std::lock_guard<std::mutex> lock(mu_);
  return cancelled_;
}

void ThreadPool::Work() {
  for (;;) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, and nothing left to run
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    job(/*cancelled=*/false);  // the job's own exceptions go to its promise
  }
}

void ParallelFor(int count, int threads, const std::function<void(int index)>& job) {
  if (threads < 1)
    throw std::invalid_argument("threads: value " + std::to_string(threads) +
                                " must be at least 1");
  if (count <= 0) return;
  std::vector<std::future<void>> done;
  done.reserve(count);
  {
    ThreadPool pool(std::min(threads, count));
    for (int i = 0; i < count; ++i) done.push_back(pool.Submit([&job, i] { job(i); }));
  }  // the pool's destructor runs every job and joins
  std::exception_ptr first;
  for (std::future<void>& f : done) {
    try {
      f.get();
    } catch (...) {
      if (!first) first = std::current_exception();
    }
  }
  if (first) std::rethrow_exception(first);
}

}  // namespace sailtraj
