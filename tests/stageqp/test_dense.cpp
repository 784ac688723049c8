// DenseKktSolver: solutions, inertia and the two failure modes.
#include <catch2/catch.hpp>

#include "belay/stageqp/dense.hpp"
#include "belay/stageqp/riccati.hpp"
#include "hand_qp.hpp"
#include "random_qp.hpp"

using namespace belay::stageqp;
using stageqp_test::random_qp;
using stageqp_test::uniform_dims;

TEST_CASE("DenseKktSolver solves the hand QP", "[stageqp][dense]") {
  const StageQp qp = stageqp_test::hand_qp();
  DenseKktSolver dense(qp);
  const FactorInfo info = dense.factor(qp);
  REQUIRE(info.inertia == Inertia::correct);
  CHECK(dense.inertia().positive == 3);
  CHECK(dense.inertia().negative == 2);
  QpSolution s = make_solution(qp);
  dense.solve(qp, s);
  CHECK(s.x[0](0) == Approx(0.5));
  CHECK(s.u[0](0) == Approx(0.5));
  CHECK(s.x[1](0) == Approx(1.0));
  CHECK(s.lambda[0](0) == Approx(-0.5));
  CHECK(s.nu[1](0) == Approx(-1.5));
}

TEST_CASE("DenseKktSolver on random QPs: residual tiny, several right-hand sides",
          "[stageqp][dense]") {
  auto dims = uniform_dims(4, 3, 2, 1, 2);
  dims[2].nx = 4;  // varying nx
  StageQp qp = random_qp(dims, 2, 7);
  DenseKktSolver dense(qp);
  REQUIRE(dense.factor(qp).inertia == Inertia::correct);
  QpSolution s = make_solution(qp);
  for (int rep = 0; rep < 3; ++rep) {
    qp[1].h.setRandom();
    qp[3].g.setRandom();
    dense.solve(qp, s);
    CHECK(kkt_residual(qp, s) < 1e-10);
  }
}

TEST_CASE("DenseKktSolver reports duplicated rows and a non-convex H", "[stageqp][dense]") {
  StageQp qp = random_qp(uniform_dims(3, 2, 2, 2, 0), 0, 3);
  qp[1].G.row(1) = qp[1].G.row(0);
  DenseKktSolver dense(qp);
  FactorInfo info = dense.factor(qp);
  CHECK(info.inertia == Inertia::rank_deficient);
  CHECK(dense.row_rank() == qp.n_row() - 1);
  QpSolution s = make_solution(qp);
  CHECK_THROWS_AS(dense.solve(qp, s), std::logic_error);

  qp = random_qp(uniform_dims(3, 2, 2, 0, 0), 0, 4);
  qp[2].H(2, 2) = -50.0;  // curvature in u_2 far below what x_3 = A x_2 + B u_2 adds back
  DenseKktSolver dense2(qp);
  info = dense2.factor(qp);
  CHECK(info.inertia == Inertia::not_positive_definite);
  CHECK(dense2.inertia().negative > qp.n_row());
}

TEST_CASE("DenseKktSolver rejects a QP of another shape", "[stageqp][dense]") {
  const StageQp qp = random_qp(uniform_dims(2, 2, 1, 0, 0), 0, 1);
  DenseKktSolver dense(qp);
  const StageQp other = random_qp(uniform_dims(2, 3, 1, 0, 0), 0, 1);
  CHECK_THROWS_WITH(dense.factor(other), Catch::Contains("stage 0"));
  StageQp bad = qp;
  bad[1].A.resize(1, 1);
  CHECK_THROWS_WITH(dense.factor(bad), Catch::Contains("A is 1 x 1"));
}

TEST_CASE("Both KKT solvers take a QP without variables or rows", "[stageqp][dense][riccati]") {
  // Found by fuzz/stageqp_fuzzer.cpp (the empty input): one stage of zero sizes. Eigen's
  // eigensolver asserts on the empty KKT matrix, so the dense solver factored nothing.
  StageQp qp({{0, 0, 0}}, 0);
  DenseKktSolver dense(qp);
  RiccatiSolver riccati(qp);
  CHECK(dense.factor(qp).inertia == Inertia::correct);
  CHECK(riccati.factor(qp).inertia == Inertia::correct);
  QpSolution s = make_solution(qp);
  CHECK_NOTHROW(dense.solve(qp, s));
  CHECK_NOTHROW(riccati.solve(qp, s));
  CHECK(s.x[0].size() == 0);
}
