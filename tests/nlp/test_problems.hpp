// Small NLPs with known solutions, shared by the tests of core/nlp and of the NLP backends.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "belay/nlp/problem.hpp"

namespace belay::nlp::test {

inline constexpr double inf = std::numeric_limits<double>::infinity();

// Fixed data in members; derived classes fill them and implement the evaluations.
class TestProblem : public Problem {
 public:
  int n_var() const override { return static_cast<int>(x_lb.size()); }
  int n_con() const override { return static_cast<int>(g_lb.size()); }
  void bounds(std::span<double> xl, std::span<double> xu, std::span<double> gl,
              std::span<double> gu) const override {
    std::copy(x_lb.begin(), x_lb.end(), xl.begin());
    std::copy(x_ub.begin(), x_ub.end(), xu.begin());
    std::copy(g_lb.begin(), g_lb.end(), gl.begin());
    std::copy(g_ub.begin(), g_ub.end(), gu.begin());
  }
  void initial_guess(std::span<double> x) const override {
    std::copy(x0.begin(), x0.end(), x.begin());
  }
  const Pattern& jacobian_pattern() const override { return jac; }
  const Pattern& hessian_pattern() const override { return hess; }

  // A dense m x n Jacobian pattern, row by row, and a dense lower-triangle Hessian, row by row.
  void dense_patterns() {
    const int n = n_var(), m = n_con();
    jac = {m, n, {}, {}};
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) jac.row.push_back(i), jac.col.push_back(j);
    hess = {n, n, {}, {}};
    for (int i = 0; i < n; ++i)
      for (int j = 0; j <= i; ++j) hess.row.push_back(i), hess.col.push_back(j);
  }

  std::vector<double> x_lb, x_ub, g_lb, g_ub, x0;
  Pattern jac, hess;
};

// Hock-Schittkowski 71 (the Ipopt tutorial problem): f* = 17.0140173 at
// x* = (1, 4.7429994, 3.8211503, 1.3794082).
//   min x1 x4 (x1 + x2 + x3) + x3   s.t.  x1 x2 x3 x4 >= 25,  sum x_i^2 = 40,  1 <= x <= 5.
// `jacobian_error` / `hessian_error` are added to one entry (for the derivative checker tests).
class Hs071 : public TestProblem {
 public:
  static constexpr double f_star = 17.0140173;
  double jacobian_error = 0;  // added to d g0 / d x2 (row 0, col 2)
  double hessian_error = 0;   // added to H(3, 1)

  Hs071() {
    x_lb = {1, 1, 1, 1};
    x_ub = {5, 5, 5, 5};
    g_lb = {25, 40};
    g_ub = {inf, 40};
    x0 = {1, 5, 5, 1};
    dense_patterns();
  }
  bool eval_f(std::span<const double> x, double& f) override {
    f = x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2];
    return true;
  }
  bool eval_grad_f(std::span<const double> x, std::span<double> g) override {
    g[0] = x[0] * x[3] + x[3] * (x[0] + x[1] + x[2]);
    g[1] = x[0] * x[3];
    g[2] = x[0] * x[3] + 1;
    g[3] = x[0] * (x[0] + x[1] + x[2]);
    return true;
  }
  bool eval_g(std::span<const double> x, std::span<double> g) override {
    g[0] = x[0] * x[1] * x[2] * x[3];
    g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
    return true;
  }
  bool eval_jac_g(std::span<const double> x, std::span<double> v) override {
    v[0] = x[1] * x[2] * x[3];
    v[1] = x[0] * x[2] * x[3];
    v[2] = x[0] * x[1] * x[3] + jacobian_error;
    v[3] = x[0] * x[1] * x[2];
    for (int j = 0; j < 4; ++j) v[4 + j] = 2 * x[j];
    return true;
  }
  bool eval_hessian(std::span<const double> x, double s, std::span<const double> l,
                    std::span<double> v) override {
    // Lower triangle, row by row: (0,0) (1,0) (1,1) (2,0) (2,1) (2,2) (3,0) (3,1) (3,2) (3,3).
    v[0] = s * 2 * x[3] + 2 * l[1];
    v[1] = s * x[3] + l[0] * x[2] * x[3];
    v[2] = 2 * l[1];
    v[3] = s * x[3] + l[0] * x[1] * x[3];
    v[4] = l[0] * x[0] * x[3];
    v[5] = 2 * l[1];
    v[6] = s * (2 * x[0] + x[1] + x[2]) + l[0] * x[1] * x[2];
    v[7] = s * x[0] + l[0] * x[0] * x[2] + hessian_error;
    v[8] = s * x[0] + l[0] * x[0] * x[1];
    v[9] = 2 * l[1];
    return true;
  }
};

// Rosenbrock with x1 <= 0.5: the solution is on the bound, x* = (0.5, 0.25), f* = 0.25, and the
// bound multiplier is lam_x = (1, 0) (grad f = (-1, 0) there).
class BoundedRosenbrock : public TestProblem {
 public:
  BoundedRosenbrock() {
    x_lb = {-1.5, -inf};
    x_ub = {0.5, inf};
    x0 = {-1.2, 1};
    dense_patterns();
    jac = {0, 2, {}, {}};
  }
  bool eval_f(std::span<const double> x, double& f) override {
    f = 100 * std::pow(x[1] - x[0] * x[0], 2) + std::pow(1 - x[0], 2);
    return true;
  }
  bool eval_grad_f(std::span<const double> x, std::span<double> g) override {
    g[0] = -400 * x[0] * (x[1] - x[0] * x[0]) - 2 * (1 - x[0]);
    g[1] = 200 * (x[1] - x[0] * x[0]);
    return true;
  }
  bool eval_g(std::span<const double>, std::span<double>) override { return true; }
  bool eval_jac_g(std::span<const double>, std::span<double>) override { return true; }
  bool eval_hessian(std::span<const double> x, double s, std::span<const double>,
                    std::span<double> v) override {
    v[0] = s * (1200 * x[0] * x[0] - 400 * x[1] + 2);
    v[1] = s * (-400 * x[0]);
    v[2] = s * 200;
    return true;
  }
};

// Infeasible: x1^2 + x2^2 <= 1 and x1 + x2 >= 3.
class Infeasible : public TestProblem {
 public:
  Infeasible() {
    x_lb = {-inf, -inf};
    x_ub = {inf, inf};
    g_lb = {-inf, 3};
    g_ub = {1, inf};
    x0 = {0.5, 0.5};
    dense_patterns();
  }
  bool eval_f(std::span<const double> x, double& f) override {
    f = x[0] + 2 * x[1];
    return true;
  }
  bool eval_grad_f(std::span<const double>, std::span<double> g) override {
    g[0] = 1;
    g[1] = 2;
    return true;
  }
  bool eval_g(std::span<const double> x, std::span<double> g) override {
    g[0] = x[0] * x[0] + x[1] * x[1];
    g[1] = x[0] + x[1];
    return true;
  }
  bool eval_jac_g(std::span<const double> x, std::span<double> v) override {
    v[0] = 2 * x[0];
    v[1] = 2 * x[1];
    v[2] = 1;
    v[3] = 1;
    return true;
  }
  bool eval_hessian(std::span<const double>, double, std::span<const double> l,
                    std::span<double> v) override {
    v[0] = 2 * l[0];
    v[1] = 0;
    v[2] = 2 * l[0];
    return true;
  }
};

// A convex QP with known multipliers (convention grad f + J^T lam_g + lam_x = 0):
//   min 1/2 (x0^2 + x1^2) + 1/2 (x2 - 2)^2 + 1/2 x3^2
//   s.t. x0 + x1 = 1           lam_g0 = -0.5
//        x0 - x1 <= -0.2       lam_g1 = +0.1 (upper bound active)
//        x2 <= 1               lam_x2 = +1   (upper bound active)
//        x3 >= 1               lam_x3 = -1   (lower bound active)
// x* = (0.4, 0.6, 1, 1), f* = 0.26 + 0.5 + 0.5 = 1.26. Sparse patterns.
class EqualityQp : public TestProblem {
 public:
  static constexpr double f_star = 1.26;

  EqualityQp() {
    x_lb = {-inf, -inf, -inf, 1};
    x_ub = {inf, inf, 1, inf};
    g_lb = {1, -inf};
    g_ub = {1, -0.2};
    x0 = {0, 0, 0, 2};
    jac = {2, 4, {0, 0, 1, 1}, {0, 1, 0, 1}};
    hess = {4, 4, {0, 1, 2, 3}, {0, 1, 2, 3}};
  }
  bool eval_f(std::span<const double> x, double& f) override {
    f = 0.5 * (x[0] * x[0] + x[1] * x[1]) + 0.5 * (x[2] - 2) * (x[2] - 2) + 0.5 * x[3] * x[3];
    return true;
  }
  bool eval_grad_f(std::span<const double> x, std::span<double> g) override {
    g[0] = x[0];
    g[1] = x[1];
    g[2] = x[2] - 2;
    g[3] = x[3];
    return true;
  }
  bool eval_g(std::span<const double> x, std::span<double> g) override {
    g[0] = x[0] + x[1];
    g[1] = x[0] - x[1];
    return true;
  }
  bool eval_jac_g(std::span<const double>, std::span<double> v) override {
    v[0] = 1;
    v[1] = 1;
    v[2] = 1;
    v[3] = -1;
    return true;
  }
  bool eval_hessian(std::span<const double>, double s, std::span<const double>,
                    std::span<double> v) override {
    for (auto& e : v) e = s;
    return true;
  }
};

// min x - log(x): x* = 1, f* = 1. eval_* return false for x <= 0; from x0 = 5 the first Newton
// step lands at x = -15, so the solver must cut its step.
class LogBarrier : public TestProblem {
 public:
  int failures = 0;

  LogBarrier() {
    x_lb = {-inf};
    x_ub = {inf};
    x0 = {5};
    jac = {0, 1, {}, {}};
    hess = {1, 1, {0}, {0}};
  }
  bool eval_f(std::span<const double> x, double& f) override {
    if (!(x[0] > 0)) return ++failures, false;
    f = x[0] - std::log(x[0]);
    return true;
  }
  bool eval_grad_f(std::span<const double> x, std::span<double> g) override {
    if (!(x[0] > 0)) return ++failures, false;
    g[0] = 1 - 1 / x[0];
    return true;
  }
  bool eval_g(std::span<const double>, std::span<double>) override { return true; }
  bool eval_jac_g(std::span<const double>, std::span<double>) override { return true; }
  bool eval_hessian(std::span<const double> x, double s, std::span<const double>,
                    std::span<double> v) override {
    if (!(x[0] > 0)) return ++failures, false;
    v[0] = s / (x[0] * x[0]);
    return true;
  }
};

}  // namespace belay::nlp::test
