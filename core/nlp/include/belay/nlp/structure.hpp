// belay::nlp — reading a Problem's fixed data once, and checking it is well formed.
#pragma once

#include <string>
#include <vector>

#include "belay/nlp/problem.hpp"

namespace belay::nlp {

// All bounds of a problem, read once.
struct Bounds {
  std::vector<double> x_lb, x_ub, g_lb, g_ub;

  static Bounds of(const Problem& problem);
};

// What is wrong with a problem's sizes, bounds and sparsity patterns, one line per problem (at
// most `max_messages`, then a line counting the rest); empty if nothing. Checks: sizes >= 0,
// pattern dimensions, index ranges, the Hessian pattern in the lower triangle, lb <= ub and no
// NaN bounds. Duplicate entries are allowed (their values add up, as in Ipopt).
[[nodiscard]] std::vector<std::string> structure_problems(const Problem& problem,
                                                          int max_messages = 20);

// Throws std::invalid_argument listing structure_problems() if there is any.
void check_structure(const Problem& problem);

}  // namespace belay::nlp
