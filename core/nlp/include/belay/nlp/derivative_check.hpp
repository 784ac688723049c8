// belay::nlp — checking a Problem's exact derivatives against central finite differences.
//
//   auto report = nlp::check_derivatives(problem, x);
//   INFO(report.summary());
//   CHECK(report.ok);
//
// grad f and jac g are compared with central differences of f and g; the Hessian of the
// Lagrangian sigma f + lambda^T g with central differences of the exact gradient
// sigma grad f + jac g^T lambda. The Hessian pattern holds the lower triangle: an entry (i, j)
// stands for (i, j) and (j, i), and both are compared. Nonzero finite differences where a pattern
// has no entry are reported too ("not in pattern"). One variable is perturbed at a time, so the
// memory is O(n + m + nnz) and the cost 2n evaluations of f and g (and of grad f and jac g for the
// Hessian). The Hessian is not checked for a problem without one (Problem::has_hessian()).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "belay/nlp/problem.hpp"

namespace belay::nlp {

struct DerivativeCheckOptions {
  double step = 1e-6;       // perturbation of x_j: step * max(1, |x_j|)
  double tolerance = 1e-5;  // an entry fails if |exact - fd| > tolerance * max(1, |fd|)
  bool gradient = true;
  bool jacobian = true;
  bool hessian = true;
  double sigma = 1.0;          // objective factor of the Lagrangian
  std::vector<double> lambda;  // constraint multipliers; empty: fixed values in [-1.5, 1.5] \ 0
  int max_reported = 10;       // worst entries kept per derivative
};

struct DerivativeEntry {
  int row = 0, col = 0;  // grad f: row 0
  double exact = 0;      // the problem's value (0 if not in the pattern)
  double finite_difference = 0;
  double error = 0;  // |exact - fd| / max(1, |fd|)
  bool in_pattern = true;
};

struct DerivativeCheck {
  bool checked = false;
  double max_error = 0;
  int n_failed = 0;                    // entries above the tolerance
  std::vector<DerivativeEntry> worst;  // worst first, at most max_reported (passing ones too)
};

struct DerivativeReport {
  bool ok = true;        // no entry above the tolerance, and no problem
  double tolerance = 0;  // the one used
  DerivativeCheck gradient, jacobian, hessian;
  // Evaluations that failed (returned false) and malformed patterns; each makes ok false.
  std::vector<std::string> problems;

  // Several lines: per derivative the max error, failures and worst entries.
  [[nodiscard]] std::string summary() const;
};

// Throws std::invalid_argument if x or options.lambda have the wrong size.
[[nodiscard]] DerivativeReport check_derivatives(Problem& problem, std::span<const double> x,
                                                 const DerivativeCheckOptions& options = {});

}  // namespace belay::nlp
