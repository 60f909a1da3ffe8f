// The threads of one sweep process: N workers that run jobs handed to them and queue what
// they produced for the main thread (which alone talks to the transport and writes files).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "sweep/sweep_transport.hpp"

namespace snake::io {

class SweepPool {
 public:
  using Runner = std::function<JobOutput(long job)>;
  /// The next job for a thread, or -1 for none (the thread ends). Called from the threads.
  using Source = std::function<long()>;

  /// Threads that take their jobs from submit().
  SweepPool(int threads, Runner runner) : runner_(std::move(runner)), idle_(threads) {
    start(threads, [this] { loop(); });
  }
  /// Threads that take their jobs from `source` themselves (no wait for the main thread
  /// between jobs) until it returns -1; running() counts those still at work.
  SweepPool(int threads, Runner runner, Source source)
      : runner_(std::move(runner)), source_(std::move(source)), idle_(0), running_(threads) {
    start(threads, [this] { pull_loop(); });
  }
  int running() {
    std::lock_guard<std::mutex> lock(m_);
    return running_;
  }
  ~SweepPool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    work_cv_.notify_all();
    for (std::thread& t : threads_) t.join();
  }
  SweepPool(const SweepPool&) = delete;
  SweepPool& operator=(const SweepPool&) = delete;

  int threads() const { return static_cast<int>(threads_.size()); }
  /// Threads without a job (counting jobs submitted but not yet taken as busy).
  int idle() {
    std::lock_guard<std::mutex> lock(m_);
    return idle_;
  }
  void submit(long job) {
    {
      std::lock_guard<std::mutex> lock(m_);
      jobs_.push_back(job);
      --idle_;
    }
    work_cv_.notify_one();
  }
  /// Moves the finished outputs into `out`, waiting up to `timeout` for the first one.
  void collect(std::vector<JobOutput>& out, std::chrono::microseconds timeout) {
    std::unique_lock<std::mutex> lock(m_);
    if (done_.empty()) {
      const int running = running_;
      done_cv_.wait_for(lock, timeout, [&] { return !done_.empty() || running_ != running; });
    }
    while (!done_.empty()) {
      out.push_back(std::move(done_.front()));
      done_.pop_front();
    }
  }
  /// Wakes a collect() waiting (e.g. after a signal).
  void wake() { done_cv_.notify_all(); }

 private:
  // Starts up to `n` threads; when the system refuses one (std::system_error: an
  // address-space limit, a thread limit; -j 2000 under ulimit -v aborted) the pool runs on
  // the threads it has: threads() says how many (the caller reports it; 0 is an error).
  template <class F>
  void start(int n, F body) {
    for (int k = 0; k < n; ++k) {
      try {
        threads_.emplace_back(body);
      } catch (const std::system_error&) {
        break;
      }
    }
    const int missing = n - static_cast<int>(threads_.size());
    if (missing == 0) return;
    std::lock_guard<std::mutex> lock(m_);
    if (source_)
      running_ -= missing;
    else
      idle_ -= missing;
  }

  void loop() {
    while (true) {
      long job = -1;
      {
        std::unique_lock<std::mutex> lock(m_);
        work_cv_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
        if (stop_) return;
        job = jobs_.front();
        jobs_.pop_front();
      }
      JobOutput out = runner_(job);
      {
        std::lock_guard<std::mutex> lock(m_);
        done_.push_back(std::move(out));
        ++idle_;
      }
      done_cv_.notify_all();
    }
  }

  void pull_loop() {
    while (true) {
      const long job = source_();
      if (job < 0) break;
      JobOutput out = runner_(job);
      {
        std::lock_guard<std::mutex> lock(m_);
        done_.push_back(std::move(out));
      }
      done_cv_.notify_all();
    }
    {
      std::lock_guard<std::mutex> lock(m_);
      --running_;
    }
    done_cv_.notify_all();
  }

  Runner runner_;
  Source source_;
  std::vector<std::thread> threads_;
  std::mutex m_;
  std::condition_variable work_cv_, done_cv_;
  std::deque<long> jobs_;
  std::deque<JobOutput> done_;
  int idle_;
  int running_ = 0;
  bool stop_ = false;
};

}  // namespace snake::io
