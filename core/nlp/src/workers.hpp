// A fork-join pool for the evaluations of a StagedProblem (internal to core/nlp).
//
// run(f) calls f(0) on the calling thread and f(1) .. f(n-1) on n-1 threads that live as long as
// the pool, and returns when all have returned. The evaluations it serves take a few milliseconds
// and happen several times per solver iteration, so the threads are kept, not spawned per call.
// f must not throw (evaluations report failure through non-finite values).
#pragma once

#include <array>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "belay/nlp/staged.hpp"

namespace belay::nlp::detail {

class Workers {
 public:
  explicit Workers(int n) : n_(n) {
    for (int t = 1; t < n; ++t) threads_.emplace_back([this, t] { loop(t); });
  }
  ~Workers() {
    {
      std::lock_guard lock(m_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& th : threads_) th.join();
  }
  Workers(const Workers&) = delete;
  Workers& operator=(const Workers&) = delete;

  // Whether a call of kind `job` is worth the threads: once it has run serially for at least
  // StagedProblem::parallel_threshold().
  static constexpr int max_jobs = 8;
  bool pays(int job) const { return pays_[static_cast<std::size_t>(job)]; }
  void ran_serially(int job, double seconds, double threshold) {
    if (seconds >= threshold) pays_[static_cast<std::size_t>(job)] = true;
  }

  // f is referenced, not copied (no allocation per call); it lives until run() returns.
  void run(FnRef<int> f) {
    {
      std::lock_guard lock(m_);
      job_ = &f;
      pending_ = n_ - 1;
      ++generation_;
    }
    wake_.notify_all();
    f(0);
    std::unique_lock lock(m_);
    done_.wait(lock, [this] { return pending_ == 0; });
    job_ = nullptr;
  }

 private:
  void loop(int t) {
    unsigned long seen = 0;
    for (;;) {
      const FnRef<int>* job = nullptr;
      {
        std::unique_lock lock(m_);
        wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
        job = job_;
      }
      (*job)(t);
      std::lock_guard lock(m_);
      if (--pending_ == 0) done_.notify_one();
    }
  }

  const int n_;
  std::vector<std::thread> threads_;
  std::mutex m_;
  std::condition_variable wake_, done_;
  const FnRef<int>* job_ = nullptr;
  int pending_ = 0;
  unsigned long generation_ = 0;
  bool stop_ = false;
  std::array<bool, max_jobs> pays_{};
};

}  // namespace belay::nlp::detail
