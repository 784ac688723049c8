// GmresRefiner: a solve made with the factorization of a nearby matrix (a low-rank change, as a
// rank decision of the recursion makes) refined to the QP's own solution, against the dense
// reference and against plain iterative refinement with the same number of solves.
#include <algorithm>
#include <random>

#include <catch2/catch.hpp>

#include "belay/stageqp/dense.hpp"
#include "belay/stageqp/gmres.hpp"
#include "belay/stageqp/riccati.hpp"
#include "random_qp.hpp"

using namespace belay::stageqp;
using stageqp_test::random_matrix;
using stageqp_test::random_qp;
using stageqp_test::uniform_dims;

namespace {

// Random QP with p and rows; `near` is the same QP with stage 4's Hessian changed by a rank-r
// positive term (its inertia stays correct), so that K - M has rank r.
struct Pair {
  StageQp qp, near;
};
Pair make_pair(int rank, double size, unsigned seed) {
  Pair pr{random_qp(uniform_dims(10, 5, 3, 1, 2), 1, seed), {}};
  pr.near = pr.qp;
  std::mt19937 rng(seed + 100);
  const auto nw = static_cast<int>(pr.qp[4].H.rows());
  const Eigen::MatrixXd U = random_matrix(rng, nw, rank);
  pr.near[4].H += size * U * U.transpose();
  return pr;
}

void add(QpSolution& a, const QpSolution& b) {
  for (std::size_t k = 0; k < a.x.size(); ++k) {
    a.x[k] += b.x[k];
    a.u[k] += b.u[k];
    a.nu[k] += b.nu[k];
    if (k < a.lambda.size()) a.lambda[k] += b.lambda[k];
  }
  a.p += b.p;
}

double max_diff(const QpSolution& a, const QpSolution& b) {
  double d = (a.p - b.p).lpNorm<Eigen::Infinity>();
  for (std::size_t k = 0; k < a.x.size(); ++k) {
    d = std::max({d, (a.x[k] - b.x[k]).lpNorm<Eigen::Infinity>(),
                  (a.nu[k] - b.nu[k]).lpNorm<Eigen::Infinity>()});
    if (a.u[k].size()) d = std::max(d, (a.u[k] - b.u[k]).lpNorm<Eigen::Infinity>());
    if (k < a.lambda.size()) d = std::max(d, (a.lambda[k] - b.lambda[k]).lpNorm<Eigen::Infinity>());
  }
  return d;
}

}  // namespace

TEST_CASE("kkt_product is the residual without the right-hand side", "[stageqp][gmres]") {
  StageQp qp = random_qp(uniform_dims(6, 4, 2, 1, 2), 2, 3);
  QpSolution s = make_solution(qp);
  std::mt19937 rng(4);
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    s.x[k] = random_matrix(rng, static_cast<int>(s.x[k].size()), 1);
    s.u[k] = random_matrix(rng, static_cast<int>(s.u[k].size()), 1);
    s.nu[k] = random_matrix(rng, static_cast<int>(s.nu[k].size()), 1);
    if (k < s.lambda.size())
      s.lambda[k] = random_matrix(rng, static_cast<int>(s.lambda[k].size()), 1);
  }
  s.p = random_matrix(rng, 2, 1);
  StageQp r = qp, kv = qp;
  kkt_residual_rhs(qp, s, r);
  kkt_product(qp, s, kv);
  double d = 0;
  for (int k = 0; k < qp.n_stages(); ++k) {
    const Eigen::VectorXd h = qp[k].h;
    Eigen::VectorXd hsum = kv[k].h;
    if (k == 0)  // the p rows' sum, at stage 0 in both
      for (int j = 1; j < qp.n_stages(); ++j) hsum.tail(2) += qp[j].h.tail(2);
    hsum.head(h.size() - 2) += h.head(h.size() - 2);
    if (k == 0) hsum.tail(2) += h.tail(2);
    d = std::max({d, (hsum - r[k].h).lpNorm<Eigen::Infinity>(),
                  (kv[k].g + qp[k].g - r[k].g).lpNorm<Eigen::Infinity>()});
    if (k + 1 < qp.n_stages())
      d = std::max(d, (kv[k].b + qp[k].b - r[k].b).lpNorm<Eigen::Infinity>());
  }
  CHECK(d < 1e-12);
  CHECK(kv[0].h.norm() > 0.1);  // the product is not empty
}

TEST_CASE("GmresRefiner removes a rank-r change of the matrix in r + 1 solves",
          "[stageqp][gmres]") {
  const int rank = GENERATE(1, 2, 3);
  Pair pr = make_pair(rank, 20.0, 7 + static_cast<unsigned>(rank));
  DenseKktSolver dense(pr.qp);
  REQUIRE(dense.factor(pr.qp).inertia == Inertia::correct);
  QpSolution exact = make_solution(pr.qp);
  dense.solve(pr.qp, exact);

  RiccatiSolver near(pr.near);
  REQUIRE(near.factor(pr.near).inertia == Inertia::correct);
  QpSolution s = make_solution(pr.qp);
  near.solve(pr.qp, s);  // the QP's right-hand side, the nearby matrix's factorization
  const double r0 = kkt_residual(pr.qp, s);
  REQUIRE(r0 > 1e-2);  // the change matters

  // Plain iterative refinement with as many solves.
  QpSolution it = s, corr = make_solution(pr.qp);
  StageQp rq = pr.qp;
  for (int step = 0; step < rank + 1; ++step) {
    kkt_residual_rhs(pr.qp, it, rq);
    near.solve(rq, corr);
    add(it, corr);
  }
  const double r_richardson = kkt_residual(pr.qp, it);

  GmresRefiner gm(pr.qp, 10);
  const GmresRefiner::Outcome o = gm.refine(pr.qp, near, s, 1e-11, rank + 1);
  INFO("rank " << rank << ": initial " << r0 << ", refinement " << r_richardson << ", gmres "
               << o.residual);
  CHECK(o.initial == Approx(r0));
  CHECK(o.solves <= rank + 1);
  CHECK(o.residual == Approx(kkt_residual(pr.qp, s)).margin(1e-15));
  CHECK(o.residual < 1e-9);
  CHECK(max_diff(s, exact) < 1e-8);
  CHECK(r_richardson > 1e3 * o.residual);
}

TEST_CASE("GmresRefiner restarts, stops at its budget and never returns a worse solution",
          "[stageqp][gmres]") {
  Pair pr = make_pair(4, 50.0, 21);
  RiccatiSolver near(pr.near);
  REQUIRE(near.factor(pr.near).inertia == Inertia::correct);
  QpSolution s0 = make_solution(pr.qp);
  near.solve(pr.qp, s0);
  const double r0 = kkt_residual(pr.qp, s0);

  SECTION("no budget: unchanged") {
    QpSolution s = s0;
    GmresRefiner gm(pr.qp, 5);
    const auto o = gm.refine(pr.qp, near, s, 1e-12, 0);
    CHECK(o.solves == 0);
    CHECK(o.residual == r0);
    CHECK(max_diff(s, s0) == 0.0);
  }
  SECTION("already below tol: no solve") {
    QpSolution s = s0;
    GmresRefiner gm(pr.qp, 5);
    const auto o = gm.refine(pr.qp, near, s, 2 * r0, 10);
    CHECK(o.solves == 0);
    CHECK(max_diff(s, s0) == 0.0);
  }
  SECTION("restarted every two solves it still converges, more slowly") {
    QpSolution s = s0;
    GmresRefiner gm(pr.qp, 2);
    const auto o = gm.refine(pr.qp, near, s, 1e-10, 60);
    INFO("solves " << o.solves << ", residual " << o.residual);
    CHECK(o.residual < 1e-2 * r0);
    CHECK(o.residual <= r0);
    CHECK(o.solves <= 60);
  }
  SECTION("a budget of one solve lowers the residual or leaves it") {
    QpSolution s = s0;
    GmresRefiner gm(pr.qp, 5);
    const auto o = gm.refine(pr.qp, near, s, 1e-12, 1);
    CHECK(o.solves == 1);
    CHECK(o.residual <= r0);
    CHECK(kkt_residual(pr.qp, s) == Approx(o.residual));
  }
}

TEST_CASE("GmresRefiner refuses a bad restart and a QP of another shape", "[stageqp][gmres]") {
  StageQp qp = random_qp(uniform_dims(4, 3, 2, 1, 1), 0, 2);
  CHECK_THROWS_WITH(GmresRefiner(qp, 0), Catch::Contains("restart = 0"));
  GmresRefiner gm(qp, 3);
  StageQp other = random_qp(uniform_dims(5, 3, 2, 1, 1), 0, 2);
  RiccatiSolver solver(other);
  REQUIRE(solver.factor(other).inertia == Inertia::correct);
  QpSolution s = make_solution(other);
  CHECK_THROWS_WITH(gm.refine(other, solver, s, 1e-12, 3), Catch::Contains("shape"));
}
