#include "belay/stageqp/stage_threads.hpp"

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

namespace belay::stageqp {

namespace {

void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#else
  std::this_thread::yield();
#endif
}

// Waits until a differs from `old` and returns its new value: spinning for up to spin seconds,
// then asleep in the kernel (std::atomic::wait) until a notify.
template <class T>
T wait_change(const std::atomic<T>& a, T old, double spin) {
  const auto start = std::chrono::steady_clock::now();
  for (unsigned i = 1;; ++i) {
    const T v = a.load(std::memory_order_acquire);
    if (v != old) return v;
    cpu_relax();
    if ((i & 255U) == 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > spin)
      break;
  }
  for (;;) {
    a.wait(old, std::memory_order_acquire);
    const T v = a.load(std::memory_order_acquire);
    if (v != old) return v;
  }
}

// The work of stage k: the entries of its H, A, B, P and G (a product or residual streams them).
double stage_work(const StageQp& shape, int k) {
  const StageDims& d = shape.dims(k);
  const double nw = d.nx + d.nu + shape.np();
  const double nx1 = k + 1 < shape.n_stages() ? shape.dims(k + 1).nx : 0;
  return nw * nw + nx1 * nw + d.ng * nw + 1;
}

// Chunks per thread: enough that a late thread's share shrinks smoothly, few enough that taking
// one (an atomic increment shared by the cores) stays negligible against its work.
constexpr int chunks_per_thread = 4;

// bounds[0 .. n]: n contiguous ranges of about equal work over K items (stages of shape, or
// items of equal work if shape is null); empty ranges where K < n.
void split(const StageQp* shape, int K, int n, int* bounds) {
  auto work = [&](int k) { return shape ? stage_work(*shape, k) : 1.0; };
  double total = 0;
  for (int k = 0; k < K; ++k) total += work(k);
  bounds[0] = 0;
  double sum = 0;
  int k = 0;
  for (int t = 1; t < n; ++t) {
    const double target = total * t / n;
    // Item k goes to range t - 1 if that leaves its sum nearer the target than without it.
    while (k < K && sum + 0.5 * work(k) <= target) sum += work(k++);
    bounds[t] = k;
  }
  bounds[n] = K;
}

}  // namespace

struct StageThreads::Pool {
  double spin = 0;
  std::vector<std::thread> threads;
  // The loop being run, written by run() before it publishes it.
  std::vector<int> bounds;  // n_chunks + 1
  int n_chunks = 0;
  void* obj = nullptr;
  Call call = nullptr;
  std::atomic<int> next{0};  // the next chunk to take
  std::atomic<unsigned> generation{0};
  std::atomic<int> done{0};  // workers finished with the loop
  bool stop = false;         // published by generation like a loop
  // The first exception a chunk threw in this loop (rethrown by run() once every thread is
  // done: the callable and what it references live on the caller's stack until then).
  std::mutex failure_mutex;
  std::exception_ptr failure;

  bool each = false;  // on_every_thread: each thread runs call(t, t, t + 1) once

  void take_chunks(int t) {
    try {
      if (each) {
        call(obj, t, t, t + 1);
        return;
      }
      for (int c; (c = next.fetch_add(1, std::memory_order_relaxed)) < n_chunks;)
        call(obj, t, bounds[static_cast<std::size_t>(c)], bounds[static_cast<std::size_t>(c) + 1]);
    } catch (...) {
      next.store(n_chunks, std::memory_order_relaxed);  // the others stop taking chunks
      const std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
    }
  }

  void loop(int t) {
    unsigned seen = 0;
    for (;;) {
      seen = wait_change(generation, seen, spin);
      if (stop) return;
      take_chunks(t);
      done.fetch_add(1, std::memory_order_acq_rel);
      done.notify_one();
    }
  }
};

StageThreads::StageThreads(int n_threads, double spin_seconds) : n_(n_threads) {
  if (n_threads < 1 || n_threads > 64)
    throw std::invalid_argument("StageThreads: " + std::to_string(n_threads) +
                                " threads (allowed: 1 to 64)");
  if (!(spin_seconds >= 0)) throw std::invalid_argument("StageThreads: spin_seconds must be >= 0");
  if (n_ == 1) return;
  pool_ = std::make_unique<Pool>();
  pool_->spin = spin_seconds;
  pool_->bounds.assign(static_cast<std::size_t>(chunks_per_thread * n_) + 1, 0);
  pool_->threads.reserve(static_cast<std::size_t>(n_) - 1);
  for (int t = 1; t < n_; ++t) pool_->threads.emplace_back([p = pool_.get(), t] { p->loop(t); });
}

StageThreads::~StageThreads() {
  if (!pool_) return;
  pool_->stop = true;
  pool_->generation.fetch_add(1, std::memory_order_acq_rel);
  pool_->generation.notify_all();
  for (std::thread& th : pool_->threads) th.join();
}

std::vector<int> StageThreads::chunks(const StageQp& shape) const {
  const int n = n_ == 1 ? 1 : chunks_per_thread * n_;
  std::vector<int> b(static_cast<std::size_t>(n) + 1);
  split(&shape, shape.n_stages(), n, b.data());
  return b;
}

void StageThreads::run(const StageQp* shape, int n, void* obj, Call call) {
  if (!pool_) {
    call(obj, 0, 0, n < 0 ? 1 : n);
    return;
  }
  Pool& p = *pool_;
  p.each = n < 0;
  p.n_chunks = chunks_per_thread * n_;
  if (!p.each) split(shape, n, p.n_chunks, p.bounds.data());
  p.obj = obj;
  p.call = call;
  p.next.store(0, std::memory_order_relaxed);
  p.done.store(0, std::memory_order_relaxed);
  p.generation.fetch_add(1, std::memory_order_acq_rel);
  p.generation.notify_all();
  p.take_chunks(0);
  const int others = n_ - 1;
  for (int d = p.done.load(std::memory_order_acquire); d < others;)
    d = wait_change(p.done, d, p.spin);
  if (p.failure) std::rethrow_exception(std::exchange(p.failure, nullptr));
}

}  // namespace belay::stageqp
