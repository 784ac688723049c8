// belay::nlp::Problem — a nonlinear program as an NLP solver sees it.
//
//   minimize f(x)  subject to  x_lb <= x <= x_ub,  g_lb <= g(x) <= g_ub
//
// Transcriptions produce one; NLP solver plugins (Ipopt, NLopt) consume it. Beside this flat
// view a problem may publish its stage structure (stage_structure.hpp).
// Derivatives are exact: the constraint Jacobian and the Hessian of the
// Lagrangian sigma f + lambda^T g (lower triangle) have fixed sparsity
// patterns, given once as coordinates, and values are written in the same
// order. An equality has g_lb == g_ub; an infinite bound is +-infinity
// (std::numeric_limits<double>::infinity()).
//
// Evaluations return false if the value is not finite or cannot be computed
// at x; a solver then treats the point as invalid (Ipopt shortens its step).
//
// A problem may have no Hessian (has_hessian() false, e.g. when a numeric
// integrator gives first derivatives only): its hessian_pattern() is then
// empty, eval_hessian() returns false, and a solver must approximate second
// derivatives itself (Ipopt: hessian_approximation limited-memory).
#pragma once

#include <span>
#include <string>
#include <vector>

namespace belay::nlp {

class StageStructure;

// Coordinates of the nonzeros of a sparse matrix, in value order.
struct Pattern {
  int rows = 0;
  int cols = 0;
  std::vector<int> row;
  std::vector<int> col;
  int nnz() const { return static_cast<int>(row.size()); }
};

// A named contiguous range of variables or constraints (for logs, scaling, results).
struct Block {
  std::string name;
  int offset = 0;
  int size = 0;
};

class Problem {
 public:
  virtual ~Problem() = default;

  virtual int n_var() const = 0;
  virtual int n_con() const = 0;
  virtual void bounds(std::span<double> x_lb, std::span<double> x_ub, std::span<double> g_lb,
                      std::span<double> g_ub) const = 0;
  virtual void initial_guess(std::span<double> x0) const = 0;

  virtual const Pattern& jacobian_pattern() const = 0;  // n_con x n_var
  virtual const Pattern& hessian_pattern() const = 0;  // n_var x n_var, lower triangle (row >= col)

  virtual bool eval_f(std::span<const double> x, double& f) = 0;
  virtual bool eval_grad_f(std::span<const double> x, std::span<double> grad) = 0;
  virtual bool eval_g(std::span<const double> x, std::span<double> g) = 0;
  virtual bool eval_jac_g(std::span<const double> x, std::span<double> values) = 0;
  virtual bool eval_hessian(std::span<const double> x, double sigma, std::span<const double> lambda,
                            std::span<double> values) = 0;
  // Whether eval_hessian() gives the exact Hessian of the Lagrangian (see above).
  virtual bool has_hessian() const { return true; }

  // Optional structure, for logs and result files; empty if unknown.
  virtual std::vector<Block> variable_blocks() const { return {}; }
  virtual std::vector<Block> constraint_blocks() const { return {}; }

  // Spreads the evaluations over up to n threads if the problem can (the same results as one
  // thread); returns the number it uses. The default evaluates on the caller's thread only.
  virtual int set_threads(int n) {
    (void)n;
    return 1;
  }

  // The problem as a chain of stages, for structure-exploiting solvers (stage_structure.hpp);
  // null if it has none, and then stage_structure_error() says why. Owned by the problem.
  virtual StageStructure* stage_structure() { return nullptr; }
  virtual std::string stage_structure_error() const {
    return "the NLP does not publish a stage structure";
  }
};

}  // namespace belay::nlp
