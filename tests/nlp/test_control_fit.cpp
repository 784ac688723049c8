// nlp::fit_controls: the controls that violate a stage's rows least, with the states held.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Dense>

#include "belay/nlp/control_fit.hpp"
#include "belay/nlp/staged.hpp"
#include "test_problems.hpp"

using namespace belay;
using nlp::StagedProblem;
using sym::VectorX;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double m = 2.0, grav = 9.81;

// A mass on a vertical line, x = (height, velocity), u = (acceleration a, lifting force F, step
// h), on K stages:
//   dynamics   height' = height + h velocity,  velocity' = velocity + h a
//   stage row  m a + 0.1 a^3 - F + m g = 0        (the inverse dynamics: F holds the mass up)
//   stage row  F <= f_max                          (only with a row limit)
// The guess: every node at rest at height 1, free fall (a = -g, F = 0), h = 0.05.
struct Mass {
  const int K;
  int x(int k) const { return 5 * k; }
  int u(int k) const { return 5 * k + 2; }
  int n() const { return 5 * (K - 1) + 2; }

  Mass(int stages, double f_row_max, double f_box_max, bool log_row = false)
      : K(stages), nlp(5 * (stages - 1) + 2) {
    const VectorX X = sym::symbols("x", 2), U = sym::symbols("u", 3), XN = sym::symbols("xn", 2);
    VectorX dyn(2);
    dyn[0] = X[0] + U[2] * X[1] - XN[0];
    dyn[1] = X[1] + U[2] * U[0] - XN[1];
    VectorX all(7);
    all << X[0], X[1], U[0], U[1], U[2], XN[0], XN[1];
    const int d = nlp.add_block("dynamics", all, VectorX(0), nullptr, dyn);
    VectorX zu(5);
    zu << X[0], X[1], U[0], U[1], U[2];
    VectorX rows(log_row ? 3 : 2);
    rows[0] = m * U[0] + 0.1 * U[0] * U[0] * U[0] - U[1] + m * grav;
    rows[1] = U[1];
    if (log_row) rows[2] = sym::log(X[0]);
    const int path = nlp.add_block("path", zu, VectorX(0), nullptr, rows);
    for (int k = 0; k + 1 < K; ++k) {
      nlp.add_instance(d, {x(k), x(k) + 1, u(k), u(k) + 1, u(k) + 2, x(k + 1), x(k + 1) + 1}, {},
                       {0, 0}, {0, 0});
      std::vector<double> lo{0, -inf}, hi{0, f_row_max};
      if (log_row) lo.push_back(-inf), hi.push_back(inf);
      nlp.add_instance(path, {x(k), x(k) + 1, u(k), u(k) + 1, u(k) + 2}, {}, lo, hi);
    }
    for (int k = 0; k < K; ++k) {
      nlp.set_bounds(x(k), -10, 10);
      nlp.set_bounds(x(k) + 1, -10, 10);
      nlp.set_guess(x(k), log_row && k == 2 ? -1.0 : 1.0);
      nlp.set_guess(x(k) + 1, 0.0);
      if (k + 1 == K) break;
      nlp.set_bounds(u(k), -100, 100);
      nlp.set_bounds(u(k) + 1, -f_box_max, f_box_max);
      nlp.set_bounds(u(k) + 2, 0.01, 0.1);
      nlp.set_guess(u(k), -grav);
      nlp.set_guess(u(k) + 1, 0.0);
      nlp.set_guess(u(k) + 2, 0.05);
    }
    std::vector<StagedProblem::StageDeclaration> st;
    for (int k = 0; k + 1 < K; ++k) st.push_back({{x(k), 2}, {u(k), 3}});
    st.push_back({{x(K - 1), 2}, {}});
    nlp.declare_stages(std::move(st), {}, true);
    nlp.finalize();
  }

  std::vector<double> guess() const {
    std::vector<double> x0(static_cast<std::size_t>(n()));
    nlp.initial_guess(x0);
    return x0;
  }
  // a and F move, h is held.
  std::vector<unsigned char> movable() const {
    std::vector<unsigned char> mv(static_cast<std::size_t>(n()), 0);
    for (int k = 0; k + 1 < K; ++k)
      mv[static_cast<std::size_t>(u(k))] = 1, mv[static_cast<std::size_t>(u(k) + 1)] = 1;
    return mv;
  }
  StagedProblem nlp;
};

}  // namespace

TEST_CASE("fit_controls: a static equilibrium where one exists", "[nlp][guess]") {
  Mass mass(6, 1e3, 1e3);
  std::vector<double> x = mass.guess();
  const std::vector<double> x0 = x;
  const nlp::ControlFitReport r = nlp::fit_controls(mass.nlp, x, mass.movable());
  CHECK(r.stages == 5);
  // At the guess (free fall) the inverse dynamics miss by the cubic term, 0.1 g^3.
  CHECK(r.max_miss_before == Approx(0.1 * grav * grav * grav).epsilon(1e-12));
  CHECK(r.max_miss_after < 1e-10);
  CHECK(r.sum_squares_after < 1e-20);
  for (int k = 0; k + 1 < mass.K; ++k) {
    CHECK(std::abs(x[static_cast<std::size_t>(mass.u(k))]) < 1e-10);  // at rest
    CHECK(x[static_cast<std::size_t>(mass.u(k) + 1)] == Approx(m * grav).epsilon(1e-10));
    CHECK(x[static_cast<std::size_t>(mass.u(k) + 2)] == 0.05);  // held
  }
  for (int k = 0; k < mass.K; ++k) {  // the states are never moved
    CHECK(x[static_cast<std::size_t>(mass.x(k))] == x0[static_cast<std::size_t>(mass.x(k))]);
    CHECK(x[static_cast<std::size_t>(mass.x(k)) + 1] ==
          x0[static_cast<std::size_t>(mass.x(k)) + 1]);
  }
}

TEST_CASE("fit_controls: the least-squares compromise when a row limit forbids equilibrium",
          "[nlp][guess]") {
  // With F <= f_max < m g as a row the rows h a, m a + 0.1 a^3 - F + m g and F - f_max cannot
  // all vanish; the fit is their least-squares point, which Gauss-Newton's normal equations
  // give here (the stationarity of the sum of squares, checked directly).
  const double f_max = 15.0, h = 0.05;
  Mass mass(4, f_max, 1e3);
  std::vector<double> x = mass.guess();
  const nlp::ControlFitReport r = nlp::fit_controls(mass.nlp, x, mass.movable());
  for (int k = 0; k + 1 < mass.K; ++k) {
    const double a = x[static_cast<std::size_t>(mass.u(k))];
    const double F = x[static_cast<std::size_t>(mass.u(k) + 1)];
    const double r1 = h * a, r2 = m * a + 0.1 * a * a * a - F + m * grav, r3 = F - f_max;
    REQUIRE(r3 > 0);  // the limit is violated at the fit, so its row pulls
    const double da = h * r1 + (m + 0.3 * a * a) * r2, dF = -r2 + r3;  // half the gradient
    CHECK(std::abs(da) < 1e-9);
    CHECK(std::abs(dF) < 1e-9);
    CHECK(a < 0);  // the mass accelerates down, less than in free fall
    CHECK(a > -grav);
  }
  CHECK(r.max_miss_after < r.max_miss_before);
  CHECK(r.sum_squares_after < r.sum_squares_before);
}

TEST_CASE("fit_controls: the boxes hold", "[nlp][guess]") {
  // F boxed at 12 < m g: F ends on its box, a at the least-squares point of the two other rows.
  const double f_box = 12.0, h = 0.05;
  Mass mass(3, inf, f_box);
  std::vector<double> x = mass.guess();
  nlp::fit_controls(mass.nlp, x, mass.movable());
  for (int k = 0; k + 1 < mass.K; ++k) {
    const double a = x[static_cast<std::size_t>(mass.u(k))];
    CHECK(x[static_cast<std::size_t>(mass.u(k) + 1)] == f_box);
    const double r1 = h * a, r2 = m * a + 0.1 * a * a * a - f_box + m * grav;
    CHECK(std::abs(h * r1 + (m + 0.3 * a * a) * r2) < 1e-9);
  }
}

TEST_CASE("fit_controls: what it refuses", "[nlp][guess]") {
  SECTION("a problem without stage structure") {
    nlp::test::Hs071 hs;
    std::vector<double> x(4, 1.0);
    std::vector<unsigned char> mv(4, 1);
    CHECK_THROWS_WITH(nlp::fit_controls(hs, x, mv), Catch::Contains("needs a stage structure") &&
                                                        Catch::Contains("does not publish"));
  }
  SECTION("sizes") {
    Mass mass(3, inf, 1e3);
    std::vector<double> x = mass.guess();
    std::vector<unsigned char> mv(2, 1);
    CHECK_THROWS_WITH(nlp::fit_controls(mass.nlp, x, mv), Catch::Contains("entries"));
  }
  SECTION("a guess whose rows are not finite, naming the stage") {
    Mass mass(4, inf, 1e3, /*log_row=*/true);  // log of a negative height at node 2
    std::vector<double> x = mass.guess();
    CHECK_THROWS_WITH(nlp::fit_controls(mass.nlp, x, mass.movable()),
                      Catch::Contains("non-finite row at stage 2"));
  }
}

TEST_CASE("fit_controls: a margin aims the inequality rows inside their bounds", "[nlp][guess]") {
  // F <= 21 allows the equilibrium F = m g = 19.62, but with a margin of 0.1 the fit aims at
  // F <= 21 - 2.1 = 18.9 and settles between the two rows' wishes (least squares again).
  const double f_max = 21.0, h = 0.05, target = f_max - 0.1 * f_max;
  Mass mass(3, f_max, 1e3);
  std::vector<double> x = mass.guess();
  nlp::ControlFitOptions o;
  o.margin = 0.1;
  const nlp::ControlFitReport r = nlp::fit_controls(mass.nlp, x, mass.movable(), o);
  for (int k = 0; k + 1 < mass.K; ++k) {
    const double a = x[static_cast<std::size_t>(mass.u(k))];
    const double F = x[static_cast<std::size_t>(mass.u(k) + 1)];
    CHECK(F < m * grav);
    CHECK(F > target);
    const double r1 = h * a, r2 = m * a + 0.1 * a * a * a - F + m * grav, r3 = F - target;
    CHECK(std::abs(h * r1 + (m + 0.3 * a * a) * r2) < 1e-9);
    CHECK(std::abs(-r2 + r3) < 1e-9);
  }
  // The report measures against the rows' own bounds: F <= 21 holds, the inverse dynamics not.
  CHECK(r.max_miss_after > 0);
  CHECK(r.max_miss_after < r.max_miss_before);
  o.margin = 0.5;
  CHECK_THROWS_WITH(nlp::fit_controls(mass.nlp, x, mass.movable(), o), Catch::Contains("margin"));
}

TEST_CASE("fit_controls: a stage whose Jacobian is not finite stays where it is", "[nlp][guess]") {
  // Three stages x_k, u_k with x_{k+1} = x_k and the row sqrt(u_k) = 1: at u = 0 the row is
  // finite and its derivative is not, so that stage keeps its guess; the other one fits u = 1.
  StagedProblem p(5);  // x0 u0 x1 u1 x2
  const VectorX X = sym::symbols("x", 1), U = sym::symbols("u", 1), XN = sym::symbols("xn", 1);
  VectorX dyn(1);
  dyn[0] = X[0] - XN[0];
  VectorX all(3);
  all << X[0], U[0], XN[0];
  const int d = p.add_block("dynamics", all, VectorX(0), nullptr, dyn);
  VectorX row(1);
  row[0] = sym::sqrt(U[0]) - 1.0;
  const int r = p.add_block("root", U, VectorX(0), nullptr, row);
  for (int k = 0; k < 2; ++k) {
    p.add_instance(d, {2 * k, 2 * k + 1, 2 * k + 2}, {}, {0}, {0});
    p.add_instance(r, {2 * k + 1}, {}, {0}, {0});
    p.set_bounds(2 * k + 1, 0, 10);
  }
  p.set_guess(1, 0.0);
  p.set_guess(3, 0.25);
  p.declare_stages({{{0, 1}, {1, 1}}, {{2, 1}, {3, 1}}, {{4, 1}, {}}}, {}, true);
  p.finalize();
  std::vector<double> x(5);
  p.initial_guess(x);
  const std::vector<unsigned char> mv{0, 1, 0, 1, 0};
  nlp::ControlFitReport rep;
  REQUIRE_NOTHROW(rep = nlp::fit_controls(p, x, mv));
  CHECK(x[1] == 0.0);
  CHECK(x[3] == Approx(1.0).epsilon(1e-10));
  CHECK(rep.max_miss_after == Approx(1.0));  // the stuck stage's row
}
