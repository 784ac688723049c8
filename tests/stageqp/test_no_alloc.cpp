// RiccatiSolver::factor() and solve(), and kkt_residual_rhs() (every refinement step), do not
// allocate once the solver is built: global operator new, and malloc itself (Eigen allocates
// with malloc, not new), are replaced by counting ones.
#include <cstdlib>
#include <new>
#include <random>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "belay/stageqp/gmres.hpp"
#include "belay/stageqp/riccati.hpp"
#include "belay/stageqp/stage_threads.hpp"
#include "random_qp.hpp"
// Last: its malloc replacements must follow the system headers' declarations (mm_malloc.h).
#include "../support/counting_alloc.hpp"

using namespace belay::stageqp;
using stageqp_test::random_qp;
using stageqp_test::uniform_dims;

using belay_test::count;

TEST_CASE("the allocation counter sees new and malloc", "[stageqp][alloc]") {
  CHECK(count([] { std::vector<double> v(100); }) >= 1);
  CHECK(count([] { Eigen::MatrixXd m(20, 20); }) >= 1);
#if BELAY_TEST_COUNT_MALLOC
  CHECK(count([] { std::free(std::malloc(64)); }) == 1);
#endif
}

TEST_CASE("RiccatiSolver::factor and solve do not allocate", "[stageqp][alloc]") {
  // Every path: rows in u, state rows pushed back, a fixed initial state, p, varying sizes.
  auto dims = uniform_dims(12, 6, 3, 1, 2);
  dims[0].ng = 6;
  dims[5].ng = 4;
  dims[7].nx = 8;
  StageQp qp = random_qp(dims, 1, 5);
  qp[0].G.setZero();
  qp[0].G.leftCols(6).setIdentity();
  qp[5].G.middleCols(6, 3).setZero();  // stage 5: four state rows
  // The counter sees the library's own allocations (Eigen's mallocs inside libbelay_stageqp).
  CHECK(count([&] { RiccatiSolver probe(qp); }) > 100);  // about 20 Eigen buffers a stage
  // The last stage's two rows as a border (the default) and pushed back.
  const bool border = GENERATE(true, false);
  RiccatiOptions options;
  options.border_last_rows = border;
  RiccatiSolver solver(qp, options);
  QpSolution s = make_solution(qp);
  REQUIRE(solver.factor(qp).inertia == Inertia::correct);
  REQUIRE(solver.pushed_rows(5) == 4);
  REQUIRE(solver.bordered_rows() == (border ? 2 : 0));
  solver.solve(qp, s);  // the first call may touch lazily built state (none expected)
  const double r0 = kkt_residual(qp, s);
  CHECK(r0 < 1e-8);
  FactorInfo info;
  const long n = count([&] {
    for (int rep = 0; rep < 3; ++rep) {
      if (rep == 1) solver.expect_wrong_inertia();  // a wrong guess: two more recursions
      info = solver.factor(qp);
      solver.solve(qp, s);
      qp[3].h(0) += 1.0;  // a second right-hand side
      solver.solve(qp, s);
    }
  });
  CHECK(info.inertia == Inertia::correct);
  CHECK(n == 0);
  CHECK(kkt_residual(qp, s) < 1e-8);
  // The refinement's residual as a right-hand side, into a QP of the same shape; its buffer
  // grows on the first call of a thread only.
  StageQp rq = qp;
  kkt_residual_rhs(qp, s, rq);
  const long nr = count([&] {
    for (int rep = 0; rep < 3; ++rep) kkt_residual_rhs(qp, s, rq);
  });
  CHECK(nr == 0);
}

TEST_CASE("RiccatiSolver with weak state rows as a border does not allocate", "[stageqp][alloc]") {
  // Stage 5's four state rows reached through a weak B_4 (weak_row_tol), and the last stage's
  // two rows: six lanes of the border, selected again at every factor().
  auto dims = uniform_dims(12, 6, 3, 1, 2);
  dims[5].ng = 4;
  StageQp qp = random_qp(dims, 1, 6);
  qp[5].G.middleCols(6, 3).setZero();
  qp[5].G.rightCols(1).setZero();  // state rows: no control and no p part
  qp[4].B *= 1e-4;
  RiccatiSolver solver(qp, RiccatiOptions{.weak_row_tol = 1e-2});
  QpSolution s = make_solution(qp);
  REQUIRE(solver.factor(qp).inertia == Inertia::correct);
  REQUIRE(solver.weak_border_rows() == 4);
  solver.solve(qp, s);
  FactorInfo info;
  const long n = count([&] {
    for (int rep = 0; rep < 3; ++rep) {
      info = solver.factor(qp);
      solver.solve(qp, s);
      qp[3].h(0) += 1.0;
      solver.solve(qp, s);
    }
  });
  CHECK(info.inertia == Inertia::correct);
  CHECK(n == 0);
  CHECK(kkt_residual(qp, s) < 1e-8);
}

TEST_CASE("RiccatiSolver::factor does not allocate when it fails either", "[stageqp][alloc]") {
  // An inertia correction factors several times per iteration, and most of those fail: the
  // failure's notes point into the solver instead of being a new string each time. With and
  // without terminal rows (a border, which expect_wrong_inertia() skips).
  const int ng_last = GENERATE(0, 2);
  StageQp qp = random_qp(uniform_dims(8, 4, 2, 1, ng_last), 0, 11);
  qp[3].H.topLeftCorner(4, 4) -= 100.0 * Eigen::MatrixXd::Identity(4, 4);  // not convex
  RiccatiSolver solver(qp);
  REQUIRE(solver.factor(qp).inertia == Inertia::not_positive_definite);
  FactorInfo info;
  const long n = count([&] {
    for (int rep = 0; rep < 3; ++rep) {
      if (rep > 0) solver.expect_wrong_inertia();
      info = solver.factor(qp);
    }
  });
  CHECK(n == 0);
  CHECK(info.inertia == Inertia::not_positive_definite);
  CHECK(info.stage >= 0);
  CHECK(std::string(info.notes).find("riccati: stage " + std::to_string(info.stage) + ": ") == 0);
}

TEST_CASE("GmresRefiner::refine does not allocate", "[stageqp][alloc]") {
  // A factorization of a nearby matrix (stage 3's Hessian changed), so that every refine() runs
  // a full Krylov cycle and restarts; with a border and p.
  StageQp qp = random_qp(uniform_dims(8, 4, 2, 1, 2), 1, 13);
  StageQp near = qp;
  std::mt19937 rng(14);
  const Eigen::MatrixXd M = stageqp_test::random_matrix(rng, static_cast<int>(near[3].H.rows()),
                                                        static_cast<int>(near[3].H.rows()));
  near[3].H += 30.0 * M * M.transpose();  // full rank: GMRES needs many steps
  RiccatiSolver solver(near);
  REQUIRE(solver.factor(near).inertia == Inertia::correct);
  GmresRefiner gmres(qp, 3);
  QpSolution s = make_solution(qp);
  solver.solve(qp, s);
  QpSolution start = s;
  gmres.refine(qp, solver, s, 1e-14, 7);  // first call: the residual scratch of this thread
  GmresRefiner::Outcome o;
  const long n = count([&] {
    for (int rep = 0; rep < 3; ++rep) {
      s = start;
      o = gmres.refine(qp, solver, s, 1e-14, 7);
    }
  });
  CHECK(n == 0);
  CHECK(o.solves == 7);  // the budget, over three cycles
  CHECK(o.residual < o.initial);
}

TEST_CASE("kkt_residual_backward and GmresRefiner with a backward tolerance do not allocate",
          "[stageqp][alloc]") {
  StageQp qp = random_qp(uniform_dims(8, 4, 2, 1, 2), 1, 15);
  StageQp near = qp;
  std::mt19937 rng(16);
  const Eigen::MatrixXd M = stageqp_test::random_matrix(rng, static_cast<int>(near[3].H.rows()),
                                                        static_cast<int>(near[3].H.rows()));
  near[3].H += 0.5 * M * M.transpose();
  RiccatiSolver solver(near);
  REQUIRE(solver.factor(near).inertia == Inertia::correct);
  GmresRefiner gmres(qp, 3);
  BackwardErrorWork work(qp);
  StageQp out(qp.all_dims(), qp.np());
  QpSolution s = make_solution(qp);
  solver.solve(qp, s);
  const QpSolution start = s;
  gmres.refine(qp, solver, s, 1e-30, 7, 1e-15);  // first calls: this thread's scratch
  kkt_residual_backward(qp, s, out, work);
  double w = 0;
  GmresRefiner::Outcome o;
  const long n = count([&] {
    for (int rep = 0; rep < 3; ++rep) {
      s = start;
      w = kkt_residual_backward(qp, s, out, work, rep > 0);
      o = gmres.refine(qp, solver, s, 1e-30, 7, 1e-15, rep > 0);
    }
  });
  CHECK(n == 0);
  CHECK(w > 1e-10);
  CHECK(o.initial_backward == Approx(w));
  CHECK(o.backward < o.initial_backward);
}

TEST_CASE("GmresRefiner and kkt_residual_backward on StageThreads do not allocate",
          "[stageqp][alloc][threads]") {
  // The loops hand chunks of stages to a worker: neither the hand-over nor the worker's stages
  // allocate, once the worker's scratch has grown (the first calls).
  StageQp qp = random_qp(uniform_dims(24, 4, 2, 1, 2), 1, 17);
  StageQp near = qp;
  near[5].H += 3.0 * Eigen::MatrixXd::Identity(near[5].H.rows(), near[5].H.cols());
  RiccatiSolver solver(near);
  REQUIRE(solver.factor(near).inertia == Inertia::correct);
  StageThreads threads(2);
  GmresRefiner gmres(qp, 3);
  gmres.set_threads(&threads);
  BackwardErrorWork work(qp);
  StageQp out(qp.all_dims(), qp.np());
  QpSolution s = make_solution(qp);
  solver.solve(qp, s);
  const QpSolution start = s;
  for (int warm = 0; warm < 3; ++warm) {
    QpSolution t = start;
    gmres.refine(qp, solver, t, 1e-30, 7, 1e-15);
    kkt_residual_backward(qp, t, out, work, false, &threads);
  }
  GmresRefiner::Outcome o;
  const long n = count([&] {
    for (int rep = 0; rep < 3; ++rep) {
      s = start;
      kkt_residual_backward(qp, s, out, work, rep > 0, &threads);
      kkt_product(qp, s, out, &threads);
      o = gmres.refine(qp, solver, s, 1e-30, 7, 1e-15, rep > 0);
    }
  });
  CHECK(n == 0);
  CHECK(o.solves >= 1);
}
