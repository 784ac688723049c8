// belay::stageqp::StageThreads — the stage-by-stage loops of a KKT solve on a few threads.
//
// A product with the KKT matrix, a residual, its backward error's denominators and the assembly
// of a stage QP are independent stage by stage: stage k reads its own blocks and its neighbours'
// vectors and writes only its own part (the p rows are summed over the stages afterwards, in
// order, by the caller). for_stages() runs such a loop on size() threads: the stages are cut into
// chunks of about equal work that the threads take in turn from a shared counter, so a worker
// that wakes late does less. Every stage's arithmetic is that of the serial loop, so the results
// are the same bits for any number of threads (tested). The Riccati recursion and its sweeps are
// sequential over the stages and stay on the caller's thread.
//
// The loops take 0.05 to 0.5 ms and come in bursts (one per GMRES step), so the hand-over must cost
// microseconds, not the tens of a condition variable's wake-up: a worker spins on an atomic
// counter for up to spin_seconds after a loop before it sleeps on it (C++20 atomic wait).
//
// If a chunk throws, the threads take no further chunks, and for_stages() rethrows the first
// exception once every thread has stopped. One loop at a time: for_stages() is not reentrant and
// not to be called from two threads at once.
#pragma once

#include <memory>
#include <type_traits>
#include <vector>

#include "belay/stageqp/stage_qp.hpp"

namespace belay::stageqp {

class StageThreads {
 public:
  // n_threads in all, the caller's included (1: every loop runs serially on the caller's thread).
  // Throws std::invalid_argument outside 1 .. 64.
  explicit StageThreads(int n_threads, double spin_seconds = 2e-4);
  ~StageThreads();
  StageThreads(const StageThreads&) = delete;
  StageThreads& operator=(const StageThreads&) = delete;

  int size() const { return n_; }

  // Calls f(t, begin, end) for contiguous chunks [begin, end) that together cover the stages
  // 0 .. n_stages - 1 once each, t (0 .. size() - 1) the thread that runs the chunk: t = 0 is the
  // calling thread, and a thread may run several chunks. The chunks are of about equal work by the
  // number of matrix entries each stage holds. Returns when every chunk is done. t tells a
  // callable which of its per-thread scratch buffers to use.
  template <class F>
  void for_stages(const StageQp& shape, F&& f) {
    run(&shape, shape.n_stages(), const_cast<void*>(static_cast<const void*>(&f)), &call<F>);
  }
  // The same over items 0 .. n - 1 of equal work (a stage loop without a StageQp at hand).
  template <class F>
  void for_items(int n, F&& f) {
    run(nullptr, n, const_cast<void*>(static_cast<const void*>(&f)), &call<F>);
  }
  // Calls f(t) once on every thread t (e.g. to size a thread's own buffers before the loops that
  // must not allocate: with chunks taken in turn, a worker may get its first one late).
  template <class F>
  void on_every_thread(F&& f) {
    auto g = [&f](int t, int, int) { f(t); };
    run(nullptr, -1, &g, &call<decltype(g)>);
  }

  // The chunks for_stages() cuts this shape into: their bounds, from 0 to shape.n_stages().
  std::vector<int> chunks(const StageQp& shape) const;

 private:
  using Call = void (*)(void*, int, int, int);
  template <class F>
  static void call(void* o, int t, int b, int e) {
    (*static_cast<std::remove_reference_t<F>*>(o))(t, b, e);
  }
  // shape null: n items of equal work; n = -1: one call per thread, on that thread.
  void run(const StageQp* shape, int n, void* obj, Call call);
  struct Pool;
  int n_ = 1;
  std::unique_ptr<Pool> pool_;
};

// for_stages() on `threads` if there are several, else a serial loop f(0, 0, n_stages).
template <class F>
void for_stages(StageThreads* threads, const StageQp& shape, F&& f) {
  if (threads && threads->size() > 1)
    threads->for_stages(shape, f);
  else
    f(0, 0, shape.n_stages());
}
template <class F>
void for_items(StageThreads* threads, int n, F&& f) {
  if (threads && threads->size() > 1)
    threads->for_items(n, f);
  else
    f(0, 0, n);
}

}  // namespace belay::stageqp
