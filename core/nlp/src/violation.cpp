#include "belay/nlp/violation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace belay::nlp {

namespace {

void scan(std::span<const double> v, const std::vector<double>& lb, const std::vector<double>& ub,
          double& worst, int& index) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    double d = 0;
    if (std::isnan(v[i]))
      d = std::numeric_limits<double>::infinity();
    else
      d = std::max({lb[i] - v[i], v[i] - ub[i], 0.0});
    if (d > worst) {
      worst = d;
      index = static_cast<int>(i);
    }
  }
}

}  // namespace

Violation violation(const Bounds& bounds, std::span<const double> x, std::span<const double> g) {
  if (x.size() != bounds.x_lb.size() || g.size() != bounds.g_lb.size())
    throw std::invalid_argument("nlp::violation: x has " + std::to_string(x.size()) +
                                " entries, g " + std::to_string(g.size()) + "; the problem has " +
                                std::to_string(bounds.x_lb.size()) + " variables and " +
                                std::to_string(bounds.g_lb.size()) + " constraints");
  Violation v;
  scan(x, bounds.x_lb, bounds.x_ub, v.bounds, v.worst_variable);
  scan(g, bounds.g_lb, bounds.g_ub, v.constraints, v.worst_constraint);
  return v;
}

Violation violation(Problem& problem, std::span<const double> x) {
  const Bounds b = Bounds::of(problem);
  if (x.size() != b.x_lb.size())
    throw std::invalid_argument("nlp::violation: x has " + std::to_string(x.size()) +
                                " entries, the problem has " + std::to_string(b.x_lb.size()) +
                                " variables");
  std::vector<double> g(b.g_lb.size());
  if (!problem.eval_g(x, g)) throw std::runtime_error("nlp::violation: eval_g failed at x");
  return violation(b, x, g);
}

double max_violation(Problem& problem, std::span<const double> x) {
  return violation(problem, x).max();
}

}  // namespace belay::nlp
