#pragma once
#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace raycontact::detail {

/// Process-wide pool of hardware_concurrency() - 1 workers that run the chunks of one parallel
/// loop at a time; the calling thread takes chunks too. Starting threads per call costs ~20-50 us
/// each, which matters for millisecond evaluations inside a time-stepping simulation. A loop
/// started from inside a chunk (nested parallelism) runs on its caller, so nothing deadlocks.
class ThreadPool {
 public:
  static ThreadPool& instance() {
    static ThreadPool pool(std::max(1u, std::thread::hardware_concurrency()) - 1);
    return pool;
  }

  /// Runs chunk(i) for i in [0, chunks) on up to `threads` threads (the caller included).
  void run(std::size_t chunks, unsigned threads, const std::function<void(std::size_t)>& chunk) {
    if (in_worker() || workers_.empty() || threads <= 1 || chunks <= 1) {
      for (std::size_t i = 0; i < chunks; ++i) chunk(i);
      return;
    }
    std::lock_guard<std::mutex> one_job(submit_);
    {
      std::lock_guard<std::mutex> lock(m_);
      job_ = &chunk;
      chunks_ = chunks;
      next_.store(0);
      pending_ = chunks;
      helpers_ = std::min<std::size_t>(threads - 1, workers_.size());
      error_ = nullptr;
      ++generation_;
    }
    wake_.notify_all();
    in_worker() = true;  // a loop nested in a chunk run by the caller must not resubmit
    work(&chunk, chunks);
    in_worker() = false;
    std::unique_lock<std::mutex> lock(m_);
    done_.wait(lock, [&] { return pending_ == 0 && busy_ == 0; });
    // No worker may join this job late (it could otherwise take chunks of the next job).
    helpers_ = 0;
    job_ = nullptr;
    if (error_) std::rethrow_exception(error_);
  }

  ~ThreadPool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    wake_.notify_all();
    for (auto& t : workers_) t.join();
  }
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

 private:
  explicit ThreadPool(unsigned n) {
    for (unsigned i = 0; i < n; ++i) workers_.emplace_back([this] { worker(); });
  }
  static bool& in_worker() {
    thread_local bool flag = false;
    return flag;
  }
  void worker() {
    in_worker() = true;
    std::size_t seen = 0;
    for (;;) {
      std::unique_lock<std::mutex> lock(m_);
      wake_.wait(lock, [&] { return stop_ || (generation_ != seen && helpers_ > 0); });
      if (stop_) return;
      seen = generation_;
      --helpers_;
      ++busy_;
      const auto* job = job_;
      const std::size_t chunks = chunks_;
      lock.unlock();
      work(job, chunks);
      lock.lock();
      --busy_;
      if (pending_ == 0 && busy_ == 0) done_.notify_all();
    }
  }
  void work(const std::function<void(std::size_t)>* job, std::size_t chunks) {
    for (;;) {
      const std::size_t i = next_.fetch_add(1);
      if (i >= chunks) return;
      try {
        (*job)(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(m_);
        if (!error_) error_ = std::current_exception();
      }
      std::lock_guard<std::mutex> lock(m_);
      if (--pending_ == 0 && busy_ == 0) done_.notify_all();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex submit_, m_;
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t)>* job_ = nullptr;
  std::size_t chunks_ = 0, pending_ = 0, helpers_ = 0, busy_ = 0, generation_ = 0;
  std::atomic<std::size_t> next_{0};
  std::exception_ptr error_;
  bool stop_ = false;
};

}  // namespace raycontact::detail
