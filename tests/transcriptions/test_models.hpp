// Small models and terms for the transcription tests, written as plain C++ classes.
#pragma once

#include <cmath>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "belay/ocp/model.hpp"
#include "belay/ocp/problem.hpp"
#include "belay/ocp/term.hpp"

namespace belay::test {

using sym::Expr;
using sym::VectorX;

inline VectorX vec(std::initializer_list<Expr> e) {
  VectorX v(static_cast<Eigen::Index>(e.size()));
  Eigen::Index i = 0;
  for (const Expr& x : e) v[i++] = x;
  return v;
}

// p' = v, v' = a.
class DoubleIntegrator final : public ocp::Model {
 public:
  std::string name() const override { return "double_integrator"; }
  ocp::VariableSet states() const override {
    ocp::VariableSet s;
    s.add("p", -10, 10, 0.5);
    s.add("v", -20, 20, -0.25);
    return s;
  }
  ocp::VariableSet controls() const override {
    ocp::VariableSet s;
    s.add("a", -3, 3, 0.125);
    return s;
  }
  VectorX dynamics(const VectorX& x, const VectorX& u) const override { return vec({x[1], u[0]}); }
};

// theta' = omega, omega' = -sin(theta) + u (nonlinear, for Hessian structure).
class Pendulum final : public ocp::Model {
 public:
  std::string name() const override { return "pendulum"; }
  ocp::VariableSet states() const override {
    ocp::VariableSet s;
    s.add("theta");
    s.add("omega");
    return s;
  }
  ocp::VariableSet controls() const override {
    ocp::VariableSet s;
    s.add("u");
    return s;
  }
  VectorX dynamics(const VectorX& x, const VectorX& u) const override {
    using sym::sin;
    return vec({x[1], -sin(x[0]) + u[0]});
  }
};

// x' = 1: the state is the time (for quadrature tests); one control w with w' unused.
class Clock final : public ocp::Model {
 public:
  std::string name() const override { return "clock"; }
  ocp::VariableSet states() const override {
    ocp::VariableSet s;
    s.add("t");
    return s;
  }
  ocp::VariableSet controls() const override {
    ocp::VariableSet s;
    s.add("w");
    return s;
  }
  VectorX dynamics(const VectorX&, const VectorX&) const override { return vec({Expr(1.0)}); }
};

// B1: cart-pole swing-up (Kelly 2017). x = [q1, q2, dq1, dq2], u = force.
class CartPole final : public ocp::Model {
 public:
  std::string name() const override { return "cart_pole"; }
  ocp::VariableSet states() const override {
    ocp::VariableSet s;
    s.add("q1", -2, 2);
    s.add("q2");
    s.add("dq1");
    s.add("dq2");
    return s;
  }
  ocp::VariableSet controls() const override {
    ocp::VariableSet s;
    s.add("u", -20, 20);
    return s;
  }
  VectorX dynamics(const VectorX& x, const VectorX& u) const override {
    using sym::cos;
    using sym::sin;
    const double m1 = 1.0, m2 = 0.3, l = 0.5, g = 9.81;
    const Expr s = sin(x[1]), c = cos(x[1]);
    const Expr ddq1 =
        (l * m2 * s * x[3] * x[3] + u[0] + m2 * g * c * s) / (m1 + m2 * (1.0 - c * c));
    const Expr ddq2 = -(l * m2 * c * s * x[3] * x[3] + u[0] * c + (m1 + m2) * g * s) /
                      (l * m1 + l * m2 * (1.0 - c * c));
    return vec({x[2], x[3], ddq1, ddq2});
  }
};

// B3: brachistochrone. x = [x, y, v], u = theta.
class Brachistochrone final : public ocp::Model {
 public:
  std::string name() const override { return "brachistochrone"; }
  ocp::VariableSet states() const override {
    ocp::VariableSet s;
    s.add("x");
    s.add("y");
    s.add("v");
    return s;
  }
  ocp::VariableSet controls() const override {
    constexpr double deg = std::numbers::pi / 180;
    ocp::VariableSet s;
    s.add("theta", 0.01 * deg, 179.9 * deg);
    return s;
  }
  VectorX dynamics(const VectorX& x, const VectorX& u) const override {
    using sym::cos;
    using sym::sin;
    const double g = 9.80665;
    return vec({x[2] * sin(u[0]), -x[2] * cos(u[0]), g * cos(u[0])});
  }
};

// A term given by a function of the Stage.
class FnTerm final : public ocp::Term {
 public:
  using Build = std::function<ocp::TermOutput(const ocp::Stage&)>;
  FnTerm(std::string family, ocp::Placement placement, Build build, bool needs_controls = false,
         std::vector<ocp::Box> boxes = {})
      : family_(std::move(family)),
        placement_(std::move(placement)),
        build_(std::move(build)),
        needs_controls_(needs_controls),
        boxes_(std::move(boxes)) {}

  // Stage parameters: n per node, given by a function of the node.
  FnTerm& with_stage_params(int n, std::function<void(int, std::span<double>)> fill) {
    n_params_ = n;
    fill_ = std::move(fill);
    return *this;
  }

  std::string family() const override { return family_; }
  const ocp::Placement& placement() const override { return placement_; }
  bool needs_controls() const override { return needs_controls_; }
  int n_stage_params() const override { return n_params_; }
  void stage_params(int node, std::span<double> values) const override {
    if (fill_) fill_(node, values);
  }
  ocp::TermOutput build(const ocp::Stage& stage) const override {
    ++builds;
    return build_(stage);
  }
  std::vector<ocp::Box> boxes() const override { return boxes_; }

  mutable int builds = 0;

 private:
  std::string family_;
  ocp::Placement placement_;
  Build build_;
  bool needs_controls_;
  std::vector<ocp::Box> boxes_;
  int n_params_ = 0;
  std::function<void(int, std::span<double>)> fill_;
};

inline ocp::TermOutput cost_output(const Expr& c) {
  ocp::TermOutput out;
  out.has_cost = true;
  out.cost = c;
  return out;
}
inline ocp::TermOutput running_output(const Expr& L) {
  ocp::TermOutput out;
  out.has_running_cost = true;
  out.running_cost = L;
  return out;
}
inline ocp::TermOutput rows_output(const VectorX& g, std::vector<double> lower,
                                   std::vector<double> upper) {
  ocp::TermOutput out;
  out.rows.g = g;
  out.rows.lower = std::move(lower);
  out.rows.upper = std::move(upper);
  return out;
}

// Boxes fixing every named variable to a value at the term's nodes (a term without outputs).
inline std::shared_ptr<FnTerm> fix(std::string family, ocp::Placement where,
                                   const std::vector<std::pair<std::string, double>>& values) {
  std::vector<ocp::Box> boxes;
  for (const auto& [name, v] : values) boxes.push_back({name, v, v});
  return std::make_shared<FnTerm>(
      std::move(family), std::move(where), [](const ocp::Stage&) { return ocp::TermOutput{}; },
      false, std::move(boxes));
}

// B1 as a Problem (N intervals, T = 2).
inline ocp::Problem cart_pole_problem(int N) {
  ocp::Problem pb(std::make_shared<CartPole>());
  ocp::Horizon h;
  h.intervals = N;
  h.T = 2.0;
  pb.set_horizon(h);
  pb.add_term(fix("initial_state", ocp::Placement::initial(),
                  {{"q1", 0}, {"q2", 0}, {"dq1", 0}, {"dq2", 0}}));
  pb.add_term(fix("final_state", ocp::Placement::final_node(),
                  {{"q1", 1}, {"q2", std::numbers::pi}, {"dq1", 0}, {"dq2", 0}}));
  pb.add_term(std::make_shared<FnTerm>(
      "effort", ocp::Placement::intervals(),
      [](const ocp::Stage& s) { return cost_output(s.dt * s.u[0] * s.u[0]); }, true));
  ocp::Guess g;
  for (int k = 0; k <= N; ++k) {
    const double a = static_cast<double>(k) / N;
    g.x.push_back({a * 1.0, a * std::numbers::pi, 0.0, 0.0});
  }
  g.u.assign(static_cast<std::size_t>(N), {0.0});
  pb.set_guess(g);
  return pb;
}

// B3 as a Problem (N intervals, free T in [0.5, 10], guess 2).
inline ocp::Problem brachistochrone_problem(int N) {
  constexpr double deg = std::numbers::pi / 180;
  ocp::Problem pb(std::make_shared<Brachistochrone>());
  ocp::Horizon h;
  h.intervals = N;
  h.mode = ocp::TimeMode::free;
  h.T = 2.0;
  h.T_min = 0.5;
  h.T_max = 10.0;
  pb.set_horizon(h);
  pb.add_term(fix("initial_state", ocp::Placement::initial(), {{"x", 0}, {"y", 10}, {"v", 0}}));
  pb.add_term(fix("final_state", ocp::Placement::final_node(), {{"x", 10}, {"y", 5}}));
  pb.add_term(
      std::make_shared<FnTerm>("time", ocp::Placement::final_node(),
                               [](const ocp::Stage& s) { return cost_output(s.variable("T")); }));
  ocp::Guess g;
  for (int k = 0; k <= N; ++k) {
    const double a = static_cast<double>(k) / N;
    g.x.push_back({10 * a, 10 - 5 * a, 9.9 * a});
    if (k < N) g.u.push_back({(5 + (100.5 - 5) * a) * deg});
  }
  pb.set_guess(g);
  return pb;
}

}  // namespace belay::test
