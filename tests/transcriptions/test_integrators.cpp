// Tests of the explicit symbolic integrators: Euler and RK4, with substeps.
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "belay/integrators/euler.hpp"
#include "belay/integrators/rk4.hpp"
#include "belay/sym/function.hpp"
#include "test_models.hpp"

using namespace belay;
using belay::test::vec;
using sym::Expr;
using sym::VectorX;

namespace {

// x' = [x1, -sin(x0) + u x1] (nonlinear, control-dependent).
VectorX rhs(const VectorX& x, const VectorX& u) {
  using sym::sin;
  return vec({x[1], -sin(x[0]) + u[0] * x[1]});
}
Eigen::Vector2d rhs_d(const Eigen::Vector2d& x, double u) {
  return {x[1], -std::sin(x[0]) + u * x[1]};
}

Eigen::Vector2d rk4_d(Eigen::Vector2d x, double u, double h) {
  const Eigen::Vector2d k1 = rhs_d(x, u);
  const Eigen::Vector2d k2 = rhs_d(x + h / 2 * k1, u);
  const Eigen::Vector2d k3 = rhs_d(x + h / 2 * k2, u);
  const Eigen::Vector2d k4 = rhs_d(x + h * k3, u);
  return x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
}

// The step as a compiled Function of (x, u, h), evaluated at a point.
std::vector<double> eval_step(const ocp::Integrator& integ, const std::vector<double>& x0,
                              double u0, double h0) {
  const VectorX x = sym::symbols("x", 2), u = sym::symbols("u", 1);
  const Expr h = Expr::symbol("h");
  const VectorX xn = integ.step(rhs, x, u, h);
  sym::Function f("step", {{"x", x}, {"u", u}, {"h", h}}, {{"xn", xn}});
  return f({x0, {u0}, {h0}})[0];
}

}  // namespace

TEST_CASE("RK4 with two substeps equals two hand-computed RK4 steps", "[integrator]") {
  const integrators::Rk4 rk4(2);
  CHECK(rk4.name() == "rk4");
  CHECK(rk4.substeps() == 2);
  const double h = 0.3, u = 0.7;
  const Eigen::Vector2d x0(0.4, -1.1);
  const Eigen::Vector2d expect = rk4_d(rk4_d(x0, u, h / 2), u, h / 2);
  const auto got = eval_step(rk4, {x0[0], x0[1]}, u, h);
  REQUIRE(got.size() == 2);
  CHECK(got[0] == Approx(expect[0]).epsilon(1e-14));
  CHECK(got[1] == Approx(expect[1]).epsilon(1e-14));

  const auto one = eval_step(integrators::Rk4(), {x0[0], x0[1]}, u, h);
  const Eigen::Vector2d expect1 = rk4_d(x0, u, h);
  CHECK(one[0] == Approx(expect1[0]).epsilon(1e-14));
  CHECK(one[1] == Approx(expect1[1]).epsilon(1e-14));
}

TEST_CASE("RK4 on x' = x is the 4th-order Taylor polynomial", "[integrator]") {
  const integrators::Rk4 rk4;
  const VectorX x = sym::symbols("x", 1), u(0);
  const Expr h = Expr::symbol("h");
  const VectorX xn = rk4.step([](const VectorX& y, const VectorX&) { return y; }, x, u, h);
  sym::Function f("step", {{"x", x}, {"h", h}}, {{"xn", xn}});
  const double hv = 0.2;
  CHECK(f({{1.5}, {hv}})[0][0] ==
        Approx(1.5 * (1 + hv + hv * hv / 2 + hv * hv * hv / 6 + hv * hv * hv * hv / 24)));
}

TEST_CASE("Euler with substeps equals the hand-written loop", "[integrator]") {
  for (int n : {1, 3}) {
    const integrators::Euler euler(n);
    CHECK(euler.name() == "euler");
    const double h = 0.25, u = -0.4;
    Eigen::Vector2d x(0.9, 0.3);
    const auto got = eval_step(euler, {x[0], x[1]}, u, h);
    for (int i = 0; i < n; ++i) x = x + h / n * rhs_d(x, u);
    CHECK(got[0] == Approx(x[0]).epsilon(1e-14));
    CHECK(got[1] == Approx(x[1]).epsilon(1e-14));
  }
}

TEST_CASE("integrators keep exact second derivatives", "[integrator]") {
  // The step of x' = x^2 (one Euler step) is x + h x^2: d2/dx2 = 2h, d2/dxdh = 2x.
  const integrators::Euler euler;
  const VectorX x = sym::symbols("x", 1);
  const Expr h = Expr::symbol("h");
  const VectorX xn = euler.step([](const VectorX& y, const VectorX&) { return vec({y[0] * y[0]}); },
                                x, VectorX(0), h);
  VectorX z(2);
  z << x[0], h;
  sym::Function f("step", {{"z", z}}, {{"xn", xn}});
  const sym::Function H = f.hessian(0, 0);
  const auto v = H({{0.5, 0.1}})[0];
  // lower triangle of [[2h, 2x], [2x, 0]]: (0,0) and (1,0)
  REQUIRE(H.nnz_out(0) == 2);
  CHECK(v[0] == Approx(0.2));
  CHECK(v[1] == Approx(1.0));
}

TEST_CASE("integrators refuse bad substeps and inconsistent right-hand sides", "[integrator]") {
  CHECK_THROWS_AS(integrators::Euler(0), std::invalid_argument);
  CHECK_THROWS_AS(integrators::Rk4(-1), std::invalid_argument);
  const VectorX x = sym::symbols("x", 2);
  auto bad = [](const VectorX&, const VectorX&) { return vec({Expr(1.0)}); };
  CHECK_THROWS_AS(integrators::Rk4().step(bad, x, VectorX(0), Expr(0.1)), std::invalid_argument);
  CHECK_THROWS_AS(integrators::Euler().step(ocp::Ode{}, x, VectorX(0), Expr(0.1)),
                  std::invalid_argument);
}
