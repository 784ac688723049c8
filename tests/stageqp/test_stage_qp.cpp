// StageQp's construction and sizes, make_solution, kkt_residual on a QP solved by hand.
#include <cmath>
#include <limits>
#include <stdexcept>

#include <catch2/catch.hpp>

#include "belay/stageqp/stage_qp.hpp"
#include "hand_qp.hpp"

using namespace belay::stageqp;

using stageqp_test::hand_qp;
using stageqp_test::hand_solution;

TEST_CASE("StageQp sizes every block from the stage dims", "[stageqp]") {
  StageQp qp({{3, 2, 1}, {4, 1, 0}, {2, 0, 2}}, 1);
  REQUIRE(qp.n_stages() == 3);
  CHECK(qp.np() == 1);
  CHECK(qp.n_var() == 3 + 2 + 4 + 1 + 2 + 1);
  CHECK(qp.n_row() == 1 + 4 + 0 + 2 + 2);
  CHECK(qp[0].H.rows() == 6);
  CHECK(qp[0].A.rows() == 4);
  CHECK(qp[0].A.cols() == 3);
  CHECK(qp[1].B.cols() == 1);
  CHECK(qp[1].P.rows() == 2);
  CHECK(qp[2].A.size() == 0);
  CHECK(qp[2].G.rows() == 2);
  CHECK(qp[2].G.cols() == 3);
  CHECK(qp[0].H.isZero());
  QpSolution s = make_solution(qp);
  CHECK(s.x[1].size() == 4);
  CHECK(s.u[0].size() == 2);
  CHECK(s.lambda.size() == 2);
  CHECK(s.lambda[0].size() == 4);
  CHECK(s.nu[2].size() == 2);
  CHECK(s.p.size() == 1);
}

TEST_CASE("StageQp rejects bad dims", "[stageqp]") {
  CHECK_THROWS_WITH(StageQp({{2, 1, 0}, {2, 1, 0}}, 0),
                    Catch::Contains("stage 1") && Catch::Contains("nu = 1"));
  CHECK_THROWS_AS(StageQp(std::vector<StageDims>{}, 0), std::invalid_argument);
  CHECK_THROWS_WITH(StageQp({{2, -1, 0}, {2, 0, 0}}, 0), Catch::Contains("negative"));
  CHECK_THROWS_WITH(StageQp({{2, 1, 0}, {2, 0, 0}}, -1), Catch::Contains("np"));
}

TEST_CASE("kkt_residual is zero at the solution and measures a wrong one", "[stageqp]") {
  const StageQp qp = hand_qp();
  QpSolution s = hand_solution();
  CHECK(kkt_residual(qp, s) == 0.0);
  s.x[0](0) = 0.6;  // stationarity in x0 and the dynamics are both off by 0.1
  CHECK(kkt_residual(qp, s) == Approx(0.1));
  s.x[0](0) = 0.5;
  s.nu[1](0) = -1.0;  // stationarity in x1 off by 0.5
  CHECK(kkt_residual(qp, s) == Approx(0.5));
  // The same measure from the residual as a right-hand side.
  StageQp r = qp;
  kkt_residual_rhs(qp, s, r);
  CHECK(max_abs_rhs(r) == Approx(0.5));
  s.nu[1](0) = std::numeric_limits<double>::quiet_NaN();
  CHECK(std::isnan(kkt_residual(qp, s)));
  kkt_residual_rhs(qp, s, r);
  CHECK(std::isnan(max_abs_rhs(r)));
  QpSolution wrong = make_solution(qp);
  wrong.x[1].resize(2);
  CHECK_THROWS_WITH(kkt_residual(qp, wrong), Catch::Contains("x[1]"));
}
