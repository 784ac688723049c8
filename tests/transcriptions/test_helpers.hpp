// Helpers shared by the transcription tests: random points, a fixed horizon, the double
// integrator problem and the derivative check at random points.
#pragma once

#include <catch2/catch.hpp>

#include <random>
#include <utility>
#include <vector>

#include "belay/nlp/derivative_check.hpp"
#include "test_models.hpp"

namespace belay::test {

// Index of entry (r, c) in a pattern, or -1.
inline int find(const nlp::Pattern& p, int r, int c) {
  for (int k = 0; k < p.nnz(); ++k)
    if (p.row[k] == r && p.col[k] == c) return k;
  return -1;
}

inline std::vector<double> random_point(int n, unsigned seed, double lo = -1, double hi = 1) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> d(lo, hi);
  std::vector<double> z(static_cast<std::size_t>(n));
  for (double& v : z) v = d(gen);
  return z;
}

inline ocp::Horizon fixed_horizon(int N, double T) {
  ocp::Horizon h;
  h.intervals = N;
  h.T = T;
  return h;
}

// The double integrator with x(0) = [1, 0] as rows, sum dt a^2 and a final cost p^2 + v^2.
inline ocp::Problem double_integrator_problem(const ocp::Horizon& h) {
  ocp::Problem pb(std::make_shared<DoubleIntegrator>());
  pb.set_horizon(h);
  pb.add_term(
      std::make_shared<FnTerm>("initial", ocp::Placement::initial(), [](const ocp::Stage& s) {
        return rows_output(vec({s.x[0] - 1.0, s.x[1]}), {0, 0}, {0, 0});
      }));
  pb.add_term(std::make_shared<FnTerm>(
      "effort", ocp::Placement::intervals(),
      [](const ocp::Stage& s) { return cost_output(s.dt * s.u[0] * s.u[0]); }, true));
  pb.add_term(std::make_shared<FnTerm>(
      "final", ocp::Placement::final_node(),
      [](const ocp::Stage& s) { return cost_output(s.x[0] * s.x[0] + s.x[1] * s.x[1]); }));
  return pb;
}

// Gradient, Jacobian and Lagrangian Hessian against finite differences at three random points;
// `positive` pins variables that must stay positive (a dt, T) to v * (1 + 0.1 seed).
inline void check_derivatives_at_random_points(
    nlp::Problem& nlp, const std::vector<std::pair<int, double>>& positive = {}) {
  for (unsigned seed : {1u, 2u, 3u}) {
    auto z = random_point(nlp.n_var(), seed);
    for (auto [i, v] : positive) z[static_cast<std::size_t>(i)] = v * (1 + 0.1 * seed);
    const auto report = nlp::check_derivatives(nlp, z);
    INFO(report.summary());
    CHECK(report.ok);
    CHECK(report.gradient.checked);
    CHECK(report.jacobian.checked);
    CHECK(report.hessian.checked);
  }
}

}  // namespace belay::test
