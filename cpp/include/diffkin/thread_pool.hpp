// diffkin::ThreadPool: the worker threads of the batched kernels, started once and kept. A
// sleeping thread takes tens of microseconds to wake on a virtual machine, as long as a
// thread takes to start, so workers and caller spin for a while (kSpin) before they sleep:
// batches that follow each other hand over in well under a microsecond, and after the last
// one the workers stop spinning within kSpin.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <cstdlib>
#include <exception>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "error.hpp"
#if defined(__unix__) || defined(__APPLE__)
#include <pthread.h>
#endif
#if defined(__linux__)
#include <sched.h>
#endif

namespace diffkin {

class ThreadPool {
 public:
  /// How long an idle worker, or a caller waiting for its workers, spins before it sleeps.
  static constexpr std::chrono::microseconds kSpin{200};

  /// The most threads a pool may have.
  static constexpr std::size_t kMaxThreads = 1024;

  /// The pool the batched kernels use, started on first use: DIFFKIN_THREADS threads where
  /// that is set, else one per usable core, the calling thread among them (set_threads
  /// changes it). Throws Error(out_of_range) while DIFFKIN_THREADS is not a whole number from
  /// 1 to kMaxThreads.
  /// Never destroyed: its workers end with the process. A child made by fork() has none of
  /// them, so there every run of a pool made before the fork runs on the calling thread.
  static ThreadPool& shared() {
    static ThreadPool* const pool = [] {
      ThreadPool* made = new ThreadPool(default_threads() - 1);
#if defined(__unix__) || defined(__APPLE__)
      pthread_atfork(nullptr, nullptr, [] { forked().store(true); });
#endif
      return made;
    }();
    return *pool;
  }

  explicit ThreadPool(std::size_t workers) { start(workers); }
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  ~ThreadPool() { stop(); }

  /// The number of tasks one run can spread over threads: the workers and the caller.
  std::size_t threads() const { return threads_.load(std::memory_order_relaxed); }

  /// Makes the pool `threads` threads, the caller's among them: stops the workers (after the
  /// run in progress) and starts threads - 1 new ones. Runs on other threads meanwhile run on
  /// their own calling thread. Throws Error(out_of_range) unless 1 <= threads <= kMaxThreads.
  void resize(std::size_t threads) {
    if (threads < 1 || threads > kMaxThreads) {
      throw Error(errc::out_of_range,
                  "threads: expected 1 to " + std::to_string(kMaxThreads) + ", got " + std::to_string(threads));
    }
    std::lock_guard<std::mutex> exclusive(run_mutex_);
    stop();
    start(threads - 1);
  }

  /// Whether every worker is asleep (not spinning, not running a task): the state the pool
  /// returns to within kSpin after its last run.
  bool idle() const { return asleep_.load(std::memory_order_acquire) == threads() - 1; }

  /// Whether a run ended less than kSpin ago, so that the workers are likely spinning still:
  /// runs follow each other.
  bool warm() const {
    return ticks_now() - last_end_.load(std::memory_order_relaxed) <
           std::chrono::duration_cast<std::chrono::steady_clock::duration>(kSpin).count();
  }

  /// Runs task(i) for each i < count and returns when all have returned, rethrowing the
  /// first exception. Task 0 runs on the calling thread; tasks 1 .. threads() - 1 go to the
  /// workers (without wake, only to those spinning: the sleeping ones are left asleep), and
  /// those that no worker has taken when the caller is done it runs itself, so that a run
  /// never waits for a worker to wake. Tasks beyond threads(), or all of them while another
  /// thread's run holds the pool, run on the calling thread in turn.
  void run(std::size_t count, const std::function<void(std::size_t)>& task, bool wake = true) {
    // A run from inside a task (a batch within a batch) runs on its own thread, and never
    // tries the run mutex that this thread, or the caller it works for, holds.
    const bool nested = inside_run();
    std::unique_lock<std::mutex> exclusive(run_mutex_, std::defer_lock);
    if (!nested) exclusive.try_lock();
    const InsideRun inside;
    const std::size_t spread = exclusive && !forked() ? std::min(count, threads()) : 1;
    if (spread > 1) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        task_ = &task;
        count_ = spread;
        next_ = 1;
        pending_ = 0;
        error_ = nullptr;
        generation_.fetch_add(1, std::memory_order_release);
      }
      if (wake) wake_.notify_all();
    }
    std::exception_ptr error;
    const auto run_here = [&](std::size_t i) {
      try {
        task(i);
      } catch (...) {
        if (!error) error = std::current_exception();
      }
    };
    run_here(0);
    while (spread > 1) {  // the tasks no worker has taken
      std::size_t i;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (next_ >= count_) break;
        i = next_++;
      }
      run_here(i);
    }
    for (std::size_t i = spread; i < count; ++i) run_here(i);
    if (spread > 1) {  // every task is taken: wait for those the workers run
      spin([this] { return pending_.load(std::memory_order_acquire) == 0; });
      std::unique_lock<std::mutex> lock(mutex_);
      done_.wait(lock, [this] { return pending_ == 0; });
      task_ = nullptr;
      if (!error) error = error_;
    }
    last_end_.store(ticks_now(), std::memory_order_relaxed);
    if (error) std::rethrow_exception(error);
  }

 private:
  void start(std::size_t workers) {
    stop_ = false;
    asleep_ = 0;
    for (std::size_t i = 0; i < workers; ++i) workers_.emplace_back([this] { work(); });
    threads_.store(workers + 1, std::memory_order_relaxed);
  }

  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& worker : workers_) worker.join();
    workers_.clear();
    threads_.store(1, std::memory_order_relaxed);
  }

  /// DIFFKIN_THREADS where set, else the usable cores. Throws Error(out_of_range).
  static std::size_t default_threads() {
    const char* text = std::getenv("DIFFKIN_THREADS");
    if (!text || !*text) return usable_cores();
    char* end = nullptr;
    const long value = std::strtol(text, &end, 10);
    if (*end != '\0' || value < 1 || value > long(kMaxThreads)) {
      throw Error(errc::out_of_range, std::string("DIFFKIN_THREADS: expected a whole number of threads from 1 to ") +
                                          std::to_string(kMaxThreads) + ", got \"" + text + "\"");
    }
    return std::size_t(value);
  }

  /// Set in a child process made by fork().
  static std::atomic<bool>& forked() {
    static std::atomic<bool> flag{false};
    return flag;
  }

  /// The cores this process may run on: its CPU affinity where the system tells it (taskset,
  /// a container's cpuset), else the processor count.
  static std::size_t usable_cores() {
#if defined(__linux__)
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
#endif
    return std::max(1u, std::thread::hardware_concurrency());
  }

  /// The steady clock's time, in its ticks: what last_end_ holds.
  static std::chrono::steady_clock::rep ticks_now() {
    return std::chrono::steady_clock::now().time_since_epoch().count();
  }

  /// Spins until done() or kSpin has passed, yielding the core to any other runnable thread.
  template <class Done>
  static void spin(Done done) {
    const auto until = std::chrono::steady_clock::now() + kSpin;
    for (int k = 1; !done(); ++k) {
      std::this_thread::yield();
      if (k % 16 == 0 && std::chrono::steady_clock::now() > until) return;
    }
  }

  /// Whether this thread is running a run or a worker's task, flagged for the run's span.
  static bool& inside_run() {
    thread_local bool inside = false;
    return inside;
  }
  struct InsideRun {
    bool was = inside_run();
    InsideRun() { inside_run() = true; }
    ~InsideRun() { inside_run() = was; }
    InsideRun(const InsideRun&) = delete;
    InsideRun& operator=(const InsideRun&) = delete;
  };

  void work() {
    inside_run() = true;   // a task's own batches run on this worker
    std::size_t seen = 0;  // the generation of the latest run this worker has seen
    for (;;) {
      spin([&] { return generation_.load(std::memory_order_acquire) != seen || stop_.load(); });
      std::unique_lock<std::mutex> lock(mutex_);
      ++asleep_;
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      --asleep_;
      if (stop_) return;
      seen = generation_;
      if (next_ >= count_) continue;  // the caller ran them all: spin for the next run
      const std::size_t i = next_++;
      ++pending_;
      const std::function<void(std::size_t)>* task = task_;
      lock.unlock();
      std::exception_ptr error;
      try {
        (*task)(i);
      } catch (...) {
        error = std::current_exception();
      }
      lock.lock();
      if (error && !error_) error_ = error;
      if (--pending_ == 0) done_.notify_one();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex run_mutex_;  // held by the run in progress
  std::mutex mutex_;      // guards what follows
  std::condition_variable wake_, done_;
  const std::function<void(std::size_t)>* task_ = nullptr;
  std::atomic<std::size_t> generation_{0},
      pending_{0};  // pending_: tasks workers run now; read while spinning, written under mutex_
  std::size_t count_ = 0, next_ = 0;
  std::exception_ptr error_;
  std::atomic<bool> stop_{false};
  std::atomic<std::size_t> threads_{1};  // workers_.size() + 1, read without the lock
  std::atomic<std::size_t> asleep_{0};   // workers waiting on wake_; written under mutex_
  std::atomic<std::chrono::steady_clock::rep> last_end_{0};  // when the latest run ended
};

/// The number of threads that batches spread over when their call asks for all (threads = 0):
/// DIFFKIN_THREADS where set, else one per usable core, or what set_threads set.
inline int threads() { return static_cast<int>(ThreadPool::shared().threads()); }

/// Makes batches spread over n threads, the calling thread among them (the shared pool keeps
/// n - 1 workers). Throws Error(out_of_range) unless 1 <= n <= ThreadPool::kMaxThreads.
inline void set_threads(int n) {
  if (n < 1)
    throw Error(errc::out_of_range,
                "threads: expected 1 to " + std::to_string(ThreadPool::kMaxThreads) + ", got " + std::to_string(n));
  ThreadPool::shared().resize(std::size_t(n));
}

}  // namespace diffkin
