// kkt_residual_backward: the componentwise backward error of a KKT solution against the formula
// on the assembled matrix, its normwise fallback on rows whose terms cancel, and what it says
// about solves (a few eps at round-off, whatever the scaling). GmresRefiner's backward tolerance.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <catch2/catch.hpp>

#include "belay/stageqp/gmres.hpp"
#include "belay/stageqp/riccati.hpp"
#include "hand_qp.hpp"
#include "random_qp.hpp"

using namespace belay::stageqp;
using stageqp_test::random_matrix;
using stageqp_test::random_qp;
using stageqp_test::uniform_dims;

namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();

// A solution's entries in one vector (x, u, nu, lambda per stage, then p) and back.
template <class F>
void each_entry(QpSolution& s, F&& f) {
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    for (Eigen::VectorXd* v : {&s.x[k], &s.u[k], &s.nu[k]})
      for (Eigen::Index i = 0; i < v->size(); ++i) f((*v)(i));
    if (k < s.lambda.size())
      for (Eigen::Index i = 0; i < s.lambda[k].size(); ++i) f(s.lambda[k](i));
  }
  for (Eigen::Index i = 0; i < s.p.size(); ++i) f(s.p(i));
}
Eigen::VectorXd flat(QpSolution s) {
  std::vector<double> v;
  each_entry(s, [&](double& e) { v.push_back(e); });
  return Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// A residual laid out as kkt_residual_rhs lays it out (the p rows at stage 0), in one vector:
// per stage h's rows without p, b, g; then the p rows. `sum_p`: the p rows are summed over the
// stages first (a QP's own right-hand side, where every stage has its part).
Eigen::VectorXd flat(const StageQp& r, bool sum_p) {
  const int np = r.np();
  std::vector<double> v;
  Eigen::VectorXd p = Eigen::VectorXd::Zero(np);
  for (int k = 0; k < r.n_stages(); ++k) {
    const Eigen::Index nw = r[k].h.size() - np;
    for (Eigen::Index i = 0; i < nw; ++i) v.push_back(r[k].h(i));
    for (Eigen::Index i = 0; i < r[k].b.size(); ++i) v.push_back(r[k].b(i));
    for (Eigen::Index i = 0; i < r[k].g.size(); ++i) v.push_back(r[k].g(i));
    if (k == 0 || sum_p) p += r[k].h.tail(np);
  }
  for (Eigen::Index i = 0; i < np; ++i) v.push_back(p(i));
  return Eigen::Map<Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

// The KKT matrix, column by column from kkt_product on unit vectors.
Eigen::MatrixXd assemble(const StageQp& qp) {
  QpSolution e = make_solution(qp);
  const Eigen::Index n = flat(e).size();
  Eigen::MatrixXd K(n, n);
  StageQp out = qp;
  for (Eigen::Index j = 0; j < n; ++j) {
    Eigen::Index i = 0;
    each_entry(e, [&](double& v) { v = (i++ == j) ? 1.0 : 0.0; });
    kkt_product(qp, e, out);
    K.col(j) = flat(out, false);
  }
  return K;
}

QpSolution random_solution(const StageQp& qp, unsigned seed) {
  QpSolution s = make_solution(qp);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  each_entry(s, [&](double& v) { v = n01(rng); });
  return s;
}

// Oettli and Prager's formula on the assembled system.
double dense_backward(const StageQp& qp, const QpSolution& s) {
  const Eigen::MatrixXd K = assemble(qp);
  const Eigen::VectorXd x = flat(s), rhs = flat(qp, true);
  const Eigen::VectorXd r = K * x + rhs;
  const Eigen::VectorXd den = K.cwiseAbs() * x.cwiseAbs() + rhs.cwiseAbs();
  return (r.cwiseAbs().array() / den.array()).maxCoeff();
}

}  // namespace

TEST_CASE("kkt_residual_backward is Oettli and Prager's formula on the assembled matrix",
          "[stageqp][backward]") {
  const int np = GENERATE(0, 2);
  INFO("np = " << np);
  StageQp qp = random_qp(uniform_dims(5, 4, 2, 1, 2), np, 31);
  const QpSolution s = random_solution(qp, 32);
  BackwardErrorWork work(qp);
  StageQp out = qp, plain = qp;
  const double w = kkt_residual_backward(qp, s, out, work);
  CHECK(w == Approx(dense_backward(qp, s)).epsilon(1e-12));
  CHECK(w > 0.01);  // a random s is far from solving the system
  CHECK(w <= 1.0 + 1e-12);
  // The residual is kkt_residual_rhs's, bit for bit.
  kkt_residual_rhs(qp, s, plain);
  CHECK((flat(out, false) - flat(plain, false)).cwiseAbs().maxCoeff() == 0.0);
  // The same matrix with another solution (|K| 1 kept), then another matrix.
  const QpSolution s2 = random_solution(qp, 33);
  CHECK(kkt_residual_backward(qp, s2, out, work, true) ==
        Approx(dense_backward(qp, s2)).epsilon(1e-12));
  qp[2].H *= 3.0;
  qp[1].G(0, 0) = 40.0;
  CHECK(kkt_residual_backward(qp, s2, out, work) == Approx(dense_backward(qp, s2)).epsilon(1e-12));
}

TEST_CASE("kkt_residual_backward: a solve's backward error does not grow with the rows' scales",
          "[stageqp][backward]") {
  // Rows of 1e6 next to rows of 1 make the solve's residual grow with them (its round-off is
  // that of the large entries); the componentwise backward error stays where it was, which is
  // what makes it a stopping test for refinement that needs no tolerance per problem. One GMRES
  // solve takes it to a few eps.
  double w[2], res[2];
  for (int i = 0; i < 2; ++i) {
    const double row_scale = i == 0 ? 1.0 : 1e6;
    StageQp qp = random_qp(uniform_dims(10, 5, 3, 1, 2), 1, 41);
    for (int k = 0; k < qp.n_stages(); k += 3) {
      qp[k].G *= row_scale;
      qp[k].g *= row_scale;
    }
    RiccatiSolver solver(qp);
    REQUIRE(solver.factor(qp).inertia == Inertia::correct);
    QpSolution s = make_solution(qp);
    solver.solve(qp, s);
    BackwardErrorWork work(qp);
    StageQp out = qp;
    w[i] = kkt_residual_backward(qp, s, out, work);
    res[i] = max_abs_rhs(out);
    GmresRefiner gm(qp, 5);
    QpSolution refined = s;
    const GmresRefiner::Outcome o = gm.refine(qp, solver, refined, 0.0, 5, 8 * eps);
    INFO("row scale " << row_scale << ": backward error " << w[i] << ", residual " << res[i]
                      << "; refined in " << o.solves << " solves: " << o.backward << ", "
                      << o.residual);
    CHECK(w[i] < 1e-13);
    CHECK(o.initial_backward == w[i]);
    CHECK(o.backward <= 8 * eps);
    CHECK(o.solves >= 1);
    CHECK(o.solves <= 2);
    // One entry of the solution off by 1e-8 relative: that is no longer round-off.
    s.x[4](1) *= 1 + 1e-8;
    CHECK(kkt_residual_backward(qp, s, out, work, true) > 1e-10);
  }
  // The residual grows by orders of magnitude (2300x in the portable build, 470x in the
  // x86-64-v3 build, whose FMAs round the solve differently), the backward error by a few times
  // at most (1.0x and 3.0x).
  CHECK(res[1] > 100 * res[0]);
  CHECK(w[1] < 10 * w[0]);
  CHECK(w[0] < 10 * w[1]);
}

TEST_CASE("kkt_residual_backward measures a row whose terms cancel normwise",
          "[stageqp][backward]") {
  // Stage 2's first row reads only x_2(0), which is 1e-20 while the solution's other entries
  // are of order one: its residual, 1e-20 times the row's entry, is all of |K| |s| + |rhs| for
  // that row (ratio one), but nothing against the row's size times max |s|.
  StageQp qp = random_qp(uniform_dims(4, 3, 2, 1, 1), 0, 51);
  qp[2].G.row(0).setZero();
  qp[2].G(0, 0) = 2.0;
  qp[2].g(0) = 0.0;
  // A solve perturbed by 1e-3 relative: no row's terms share one sign (ratio 1) by chance.
  RiccatiSolver solver(qp);
  REQUIRE(solver.factor(qp).inertia == Inertia::correct);
  QpSolution s = make_solution(qp);
  solver.solve(qp, s);
  std::mt19937 rng(52);
  std::normal_distribution<double> n01(0.0, 1.0);
  each_entry(s, [&](double& v) { v *= 1 + 1e-3 * n01(rng); });
  s.x[2](0) = 1e-20;
  BackwardErrorWork work(qp);
  StageQp out = qp;
  const double w = kkt_residual_backward(qp, s, out, work);
  CHECK(out[2].g(0) == 2e-20);
  CHECK(dense_backward(qp, s) == Approx(1.0));  // the plain formula's verdict, through that row
  // s is a poor solution elsewhere too: w is its backward error over the other rows, not that
  // row's 1.
  const double elsewhere = [&] {
    Eigen::Index row = 0;  // stage 2's first g row in flat()'s layout
    for (int k = 0; k < 2; ++k) row += qp[k].h.size() + qp[k].b.size() + qp[k].g.size();
    row += qp[2].h.size() + qp[2].b.size();
    const Eigen::MatrixXd K = assemble(qp);
    const Eigen::VectorXd x = flat(s), rhs = flat(qp, true);
    const Eigen::VectorXd r = (K * x + rhs).cwiseAbs();
    const Eigen::VectorXd den = K.cwiseAbs() * x.cwiseAbs() + rhs.cwiseAbs();
    Eigen::VectorXd q = r.array() / den.array();
    CHECK(q(row) == Approx(1.0));
    q(row) = 0;
    return q.maxCoeff();
  }();
  CHECK(w == Approx(elsewhere).epsilon(1e-12));
  CHECK(w > 1e-6);
  CHECK(w < 0.1);
}

TEST_CASE("kkt_residual_backward: zero at an exact solution, NaN with a NaN",
          "[stageqp][backward]") {
  const StageQp qp = stageqp_test::hand_qp();
  QpSolution s = stageqp_test::hand_solution();
  BackwardErrorWork work(qp);
  StageQp out = qp;
  CHECK(kkt_residual_backward(qp, s, out, work) == 0.0);
  s.x[0](0) = 0.6;  // the dynamics: r = 0.1 against |x0| + |u0| + |x1| = 2.1; also stationarity
  const double w = kkt_residual_backward(qp, s, out, work, true);
  CHECK(w >= 0.1 / 2.1 - 1e-15);
  CHECK(w <= 1.0);
  s.nu[1](0) = std::numeric_limits<double>::quiet_NaN();
  CHECK(std::isnan(kkt_residual_backward(qp, s, out, work, true)));
  s.nu[1](0) = std::numeric_limits<double>::infinity();
  CHECK(std::isnan(kkt_residual_backward(qp, s, out, work, true)));
  QpSolution wrong = make_solution(qp);
  wrong.x[1].resize(2);
  CHECK_THROWS_WITH(kkt_residual_backward(qp, wrong, out, work), Catch::Contains("x[1]"));
}

TEST_CASE("GmresRefiner stops at the backward tolerance and saves solves", "[stageqp][gmres]") {
  // A factorization of a nearby matrix (a full-rank change of stage 3's Hessian): GMRES needs
  // several solves. Asked for a residual it cannot reach (1e-30) it runs until round-off stops
  // its progress; with a backward tolerance of a few eps it stops as soon as the solve is that
  // good, earlier, and the solution is as good.
  StageQp qp = random_qp(uniform_dims(8, 4, 2, 1, 2), 1, 61);
  StageQp near = qp;
  std::mt19937 rng(62);
  const Eigen::MatrixXd M =
      random_matrix(rng, static_cast<int>(near[3].H.rows()), static_cast<int>(near[3].H.rows()));
  near[3].H += 0.5 * M * M.transpose();
  RiccatiSolver solver(near);
  REQUIRE(solver.factor(near).inertia == Inertia::correct);
  QpSolution s0 = make_solution(qp);
  solver.solve(qp, s0);
  GmresRefiner gm(qp, 20);

  QpSolution full = s0;
  const GmresRefiner::Outcome a = gm.refine(qp, solver, full, 1e-30, 40);
  QpSolution early = s0;
  const GmresRefiner::Outcome b = gm.refine(qp, solver, early, 1e-30, 40, 8 * eps);
  INFO("no backward tolerance: " << a.solves << " solves, residual " << a.residual
                                 << "; backward tolerance: " << b.solves << " solves, residual "
                                 << b.residual << ", backward error " << b.initial_backward
                                 << " -> " << b.backward);
  CHECK(a.backward == 0.0);  // not computed
  CHECK(b.initial_backward > 1e-6);
  CHECK(b.backward <= 8 * eps);
  CHECK(b.solves < a.solves);
  CHECK(b.solves >= 1);
  BackwardErrorWork work(qp);
  StageQp out = qp;
  // Measured against the denominators of an earlier iterate (refine() recomputes them only
  // while the backward error is above 1e-6): the same to about that.
  CHECK(kkt_residual_backward(qp, early, out, work) == Approx(b.backward).epsilon(1e-5));
  CHECK(b.residual == max_abs_rhs(out));
  CHECK(b.residual <= 1e3 * a.residual);
  // Already below the backward tolerance: no solve.
  QpSolution again = early;
  const GmresRefiner::Outcome c = gm.refine(qp, solver, again, 1e-30, 40, 8 * eps);
  CHECK(c.solves == 0);
  CHECK(c.backward == Approx(b.backward).epsilon(1e-5));
}
