// StageThreads: its chunks cover the stages once each and are balanced by work, on_every_thread
// runs once on each thread; the stage loops of the KKT products, residuals and backward errors
// give the same bits on 2 and 3 threads as on one, and so does a GMRES refinement; an exception
// in a chunk reaches the caller; bad thread counts are refused.
#include <algorithm>
#include <atomic>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

#include "belay/stageqp/gmres.hpp"
#include "belay/stageqp/riccati.hpp"
#include "belay/stageqp/stage_threads.hpp"
#include "random_qp.hpp"

using namespace belay::stageqp;
using stageqp_test::random_matrix;
using stageqp_test::random_qp;
using stageqp_test::uniform_dims;

namespace {

// Every vector of a QP's h, b, g, bit for bit.
bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(),
                                       sizeof(double) * static_cast<std::size_t>(a.size())) == 0);
}
bool same_vectors(const StageQp& a, const StageQp& b) {
  for (int k = 0; k < a.n_stages(); ++k)
    if (!same_bits(a[k].h, b[k].h) || !same_bits(a[k].b, b[k].b) || !same_bits(a[k].g, b[k].g))
      return false;
  return true;
}
bool same_solution(const QpSolution& a, const QpSolution& b) {
  auto all = [](const std::vector<Eigen::VectorXd>& x, const std::vector<Eigen::VectorXd>& y) {
    for (std::size_t i = 0; i < x.size(); ++i)
      if (!same_bits(x[i], y[i])) return false;
    return x.size() == y.size();
  };
  return all(a.x, b.x) && all(a.u, b.u) && all(a.lambda, b.lambda) && all(a.nu, b.nu) &&
         same_bits(a.p, b.p);
}

// Stages of different sizes (a heavy middle), a global parameter.
std::vector<StageDims> mixed_dims() {
  std::vector<StageDims> d = uniform_dims(40, 6, 3, 2, 4);
  for (int k = 15; k < 22; ++k) d[static_cast<std::size_t>(k)] = StageDims{6, 12, 5};
  return d;
}

}  // namespace

TEST_CASE("StageThreads: chunks cover every stage once, balanced by work", "[stageqp][threads]") {
  const StageQp qp = random_qp(mixed_dims(), 2, 11);
  for (int n : {1, 2, 3}) {
    INFO(n << " threads");
    StageThreads threads(n);
    CHECK(threads.size() == n);
    const std::vector<int> c = threads.chunks(qp);
    REQUIRE(c.size() >= static_cast<std::size_t>(n) + 1);
    CHECK(c.front() == 0);
    CHECK(c.back() == qp.n_stages());
    CHECK(std::is_sorted(c.begin(), c.end()));
    // Each chunk's work within one stage's of its share (entries of H, A, B, P, G).
    auto work = [&](int k) {
      const double nw = qp[k].H.rows();
      return nw * nw + static_cast<double>(qp[k].A.rows()) * nw + qp[k].G.size() + 1.0;
    };
    double total = 0, biggest = 0;
    for (int k = 0; k < qp.n_stages(); ++k) {
      total += work(k);
      biggest = std::max(biggest, work(k));
    }
    const double share = total / static_cast<double>(c.size() - 1);
    for (std::size_t i = 0; i + 1 < c.size(); ++i) {
      double w = 0;
      for (int k = c[i]; k < c[i + 1]; ++k) w += work(k);
      CHECK(std::abs(w - share) <= biggest);
    }
    // for_stages: each stage once, on threads 0 .. n - 1, thread 0 the caller's.
    std::vector<std::atomic<int>> seen(static_cast<std::size_t>(qp.n_stages()));
    std::atomic<int> by_caller{0}, bad_thread{0};
    const auto caller = std::this_thread::get_id();
    for (int round = 0; round < 50; ++round)  // (the worker asleep or still spinning)
      threads.for_stages(qp, [&](int t, int begin, int end) {
        if (t < 0 || t >= n) ++bad_thread;
        if (t == 0 && std::this_thread::get_id() == caller) by_caller += end - begin;
        for (int k = begin; k < end; ++k) ++seen[static_cast<std::size_t>(k)];
      });
    for (const auto& s : seen) CHECK(s.load() == 50);
    CHECK(bad_thread.load() == 0);
    if (n == 1) CHECK(by_caller.load() == 50 * qp.n_stages());
    // on_every_thread: once on each thread, the caller's as thread 0.
    std::vector<std::thread::id> ids(static_cast<std::size_t>(n));
    std::atomic<int> calls{0};
    threads.on_every_thread([&](int t) {
      ids[static_cast<std::size_t>(t)] = std::this_thread::get_id();
      ++calls;
    });
    CHECK(calls.load() == n);
    CHECK(ids[0] == caller);
    std::sort(ids.begin(), ids.end());
    CHECK(std::unique(ids.begin(), ids.end()) == ids.end());
    // for_items: n items of equal work, also fewer items than threads.
    for (int items : {0, 1, 2, 7}) {
      std::vector<int> hits(static_cast<std::size_t>(items), 0);
      threads.for_items(items, [&](int, int begin, int end) {
        for (int i = begin; i < end; ++i) ++hits[static_cast<std::size_t>(i)];
      });
      CHECK(std::count(hits.begin(), hits.end(), 1) == items);
    }
  }
  CHECK_THROWS_WITH(StageThreads(0), Catch::Contains("0 threads (allowed: 1 to 64)"));
  CHECK_THROWS_AS(StageThreads(65), std::invalid_argument);
  CHECK_THROWS_AS(StageThreads(2, -1.0), std::invalid_argument);
}

TEST_CASE("StageThreads: products, residuals and backward errors are the serial bits",
          "[stageqp][threads]") {
  StageQp qp = random_qp(mixed_dims(), 2, 12);
  RiccatiSolver solver(qp);
  REQUIRE(solver.factor(qp).inertia == Inertia::correct);
  QpSolution s = make_solution(qp);
  solver.solve(qp, s);
  // Some error in the solution, so that the residual is not round-off only.
  std::mt19937 rng(13);
  for (auto& x : s.x) x += 1e-3 * random_matrix(rng, static_cast<int>(x.size()), 1);

  StageQp ref_product = qp, ref_residual = qp, ref_rb = qp;
  kkt_product(qp, s, ref_product);
  kkt_residual_rhs(qp, s, ref_residual);
  BackwardErrorWork ref_work(qp);
  const double ref_backward = kkt_residual_backward(qp, s, ref_rb, ref_work);
  BackwardErrorWork ref_scale(qp);
  backward_error_scale(qp, s, ref_scale);
  REQUIRE(ref_backward > 0);

  for (int n : {2, 3}) {
    INFO(n << " threads");
    StageThreads threads(n);
    for (int round = 0; round < 3; ++round) {
      StageQp product = qp, residual = qp, rb = qp;
      kkt_product(qp, s, product, &threads);
      CHECK(same_vectors(product, ref_product));
      kkt_residual_rhs(qp, s, residual, &threads);
      CHECK(same_vectors(residual, ref_residual));
      BackwardErrorWork work(qp);
      const double backward = kkt_residual_backward(qp, s, rb, work, false, &threads);
      CHECK(std::memcmp(&backward, &ref_backward, sizeof backward) == 0);
      CHECK(same_vectors(rb, ref_rb));
      CHECK(same_vectors(work.scale, ref_work.scale));
      CHECK(same_vectors(work.rows, ref_work.rows));
      BackwardErrorWork scale(qp);
      backward_error_scale(qp, s, scale, false, &threads);
      CHECK(same_vectors(scale.scale, ref_scale.scale));
      backward_error_scale(qp, s, scale, true, &threads);  // |K| 1 kept
      CHECK(same_vectors(scale.scale, ref_scale.scale));
      CHECK(same_vectors(scale.rows, ref_scale.rows));
    }
  }
}

TEST_CASE("StageThreads: a GMRES refinement on threads is the serial one", "[stageqp][threads]") {
  // The factorization of a nearby matrix, so that GMRES takes several steps.
  StageQp qp = random_qp(mixed_dims(), 1, 14);
  StageQp near = qp;
  near[17].H += 0.5 * Eigen::MatrixXd::Identity(near[17].H.rows(), near[17].H.cols());
  RiccatiSolver solver(near);
  REQUIRE(solver.factor(near).inertia == Inertia::correct);
  QpSolution s0 = make_solution(qp);
  solver.solve(qp, s0);
  GmresRefiner serial(qp, 10);
  QpSolution a = s0;
  const GmresRefiner::Outcome oa = serial.refine(qp, solver, a, 1e-14, 20, 1e-15);
  REQUIRE(oa.solves >= 2);
  StageThreads threads(2);
  GmresRefiner parallel(qp, 10);
  parallel.set_threads(&threads);
  QpSolution b = s0;
  const GmresRefiner::Outcome ob = parallel.refine(qp, solver, b, 1e-14, 20, 1e-15);
  CHECK(ob.solves == oa.solves);
  CHECK(std::memcmp(&ob.residual, &oa.residual, sizeof(double)) == 0);
  CHECK(std::memcmp(&ob.backward, &oa.backward, sizeof(double)) == 0);
  CHECK(same_solution(a, b));
}

TEST_CASE("StageThreads: an exception in a chunk reaches the caller", "[stageqp][threads]") {
  // Thrown on whichever thread runs stage 30 (the worker's or the caller's); the loop still
  // returns only after every thread has stopped, and the pool serves the next loop.
  const StageQp qp = random_qp(mixed_dims(), 0, 15);
  StageThreads threads(2);
  for (int round = 0; round < 20; ++round) {
    CHECK_THROWS_WITH(threads.for_stages(qp,
                                         [&](int, int begin, int end) {
                                           if (begin <= 30 && 30 < end)
                                             throw std::runtime_error("stage 30");
                                         }),
                      "stage 30");
    std::atomic<int> stages{0};
    threads.for_stages(qp, [&](int, int begin, int end) { stages += end - begin; });
    CHECK(stages.load() == qp.n_stages());
  }
}
