// belay::nlp — how far a point is from satisfying the bounds and constraints.
#pragma once

#include <span>

#include "belay/nlp/problem.hpp"
#include "belay/nlp/structure.hpp"

namespace belay::nlp {

// Violations are unscaled and absolute: max(lb - v, v - ub, 0) per entry, a NaN value counting
// as an infinite violation.
struct Violation {
  double bounds = 0;          // max over the variable bounds
  double constraints = 0;     // max over the constraint bounds
  int worst_variable = -1;    // index of the largest bound violation, -1 if none
  int worst_constraint = -1;  // index of the largest constraint violation, -1 if none

  double max() const { return bounds > constraints ? bounds : constraints; }
};

// From values already computed (g = g(x)); no evaluation.
[[nodiscard]] Violation violation(const Bounds& bounds, std::span<const double> x,
                                  std::span<const double> g);

// Evaluates g at x. Throws std::runtime_error if eval_g fails, std::invalid_argument on a wrong
// size of x.
[[nodiscard]] Violation violation(Problem& problem, std::span<const double> x);

// violation(problem, x).max().
[[nodiscard]] double max_violation(Problem& problem, std::span<const double> x);

}  // namespace belay::nlp
