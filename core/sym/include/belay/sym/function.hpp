// belay::sym::Function — a named, compiled map from input matrices to output matrices.
//
// A Function is built once from symbolic inputs and outputs and is then
// immutable: the expression DAG is compiled to a flat instruction list over a
// work vector whose registers are reused as soon as a value is dead.
// Evaluation runs that list on plain double buffers; it never allocates and
// never touches Expr, and several threads may evaluate one Function at once,
// each with its own Workspace (the Function is the model, the Workspace the
// data).
//
// Buffers. Input i is read as the nnz_in(i) nonzeros of sparsity_in(i) (inputs
// are dense, so that is column-major storage); output i is written as the
// nnz_out(i) nonzeros of sparsity_out(i) in CCS order (see sparsity.hpp).
// A null input pointer reads as zeros; a null output pointer is skipped.
//
// Derivatives are new Functions with the same inputs (plus multipliers for
// the Lagrangian), so they can be differentiated again. Their sparse
// outputs have exactly the structural pattern: an entry is present iff the
// output entry depends on the input entry through the expression graph.
//
// Numeric Functions. A Function may instead wrap a numeric black box that
// brings its own derivatives (an ODE integrator with sensitivities): see
// NumericFunction below. It has ports, eval(), jacobian() and, if it says so,
// lagrangian_hessian() like any Function, so code that only evaluates and
// differentiates never cares which kind it holds. Operations that need the
// expressions (expr_in/expr_out, call, generate_c, jit, gradient, hessian)
// throw std::logic_error naming the Function.
#pragma once

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "belay/sym/expr.hpp"
#include "belay/sym/sparsity.hpp"

namespace belay::sym {

// A matrix of expressions with an explicit pattern: nonzeros in CCS order.
struct SparseExpr {
  Sparsity sparsity;
  std::vector<Expr> nonzeros;

  SparseExpr() = default;
  SparseExpr(Sparsity sp, std::vector<Expr> nz);  // sizes must agree
  // Dense pattern from any dense Eigen matrix of expressions.
  template <typename Derived>
  SparseExpr(const Eigen::MatrixBase<Derived>& m)  // NOLINT(google-explicit-constructor)
      : SparseExpr(MatrixX(m)) {}
  SparseExpr(const MatrixX& m);    // NOLINT(google-explicit-constructor)
  SparseExpr(const Expr& scalar);  // NOLINT(google-explicit-constructor)

  int rows() const { return sparsity.rows(); }
  int cols() const { return sparsity.cols(); }
  int nnz() const { return sparsity.nnz(); }
  // Dense copy with structural zeros as the constant 0.
  MatrixX dense() const;
};

// A named input or output of a Function.
struct Port {
  std::string name;
  SparseExpr value;
};

class Function;

// The numeric implementation behind a numeric Function (see the top of this file). Implement
// it, then wrap it: Function(name, inputs, outputs, std::make_shared<MyImpl>(...)).
class NumericFunction {
 public:
  virtual ~NumericFunction() = default;
  // Doubles of scratch memory eval() wants from the caller's work buffer.
  virtual std::size_t n_work() const { return 0; }
  // Function::eval's contract (null input: zeros; null output: skipped). It must not throw: on
  // failure it writes NaN into the requested outputs, so that callers see a non-finite value.
  // It may be called from several threads at once.
  virtual void eval(const double* const* in, double* const* out, double* work) const noexcept = 0;
  // d out / d in, a Function (of either kind) with the same inputs and one output, sparse
  // numel(out) x numel(in); its pattern must contain every structural nonzero.
  virtual Function jacobian(int out, int in) const = 0;
  // Whether lagrangian_hessian() is provided (false: first derivatives only).
  virtual bool has_hessian() const = 0;
  // As Function::lagrangian_hessian (inputs, then "sigma" if objective >= 0, then "lambda" if
  // constraints >= 0; output "hess_lag", lower triangle). Only called if has_hessian().
  virtual Function lagrangian_hessian(const std::vector<int>& wrt, int objective,
                                      int constraints) const = 0;
};

// A port of a numeric Function: a name and a pattern (inputs must be dense).
struct NumericPort {
  std::string name;
  Sparsity sparsity;
};

class Function {
 public:
  // Per-evaluation scratch memory; one per thread.
  struct Workspace {
    std::vector<double> work;
  };

  // An empty Function (no inputs, no outputs).
  Function();
  // Inputs must be dense matrices of distinct symbols; every symbol the
  // outputs depend on must be an input. Violations throw
  // std::invalid_argument naming the Function, the port and the symbol.
  Function(std::string name, std::vector<Port> inputs, std::vector<Port> outputs);
  // A numeric Function (see NumericFunction); the same port checks apply. Throws
  // std::invalid_argument if impl is null.
  Function(std::string name, std::vector<NumericPort> inputs, std::vector<NumericPort> outputs,
           std::shared_ptr<const NumericFunction> impl);
  // True for a numeric Function.
  bool is_numeric() const;
  // Whether lagrangian_hessian() is available: always for symbolic Functions; for a numeric one,
  // what its implementation says.
  bool has_hessian() const;

  const std::string& name() const;
  int n_in() const;
  int n_out() const;
  const std::string& name_in(int i) const;
  const std::string& name_out(int i) const;
  // Index of a port by name; throws std::out_of_range listing the known names.
  int index_in(std::string_view name) const;
  int index_out(std::string_view name) const;
  const Sparsity& sparsity_in(int i) const;
  const Sparsity& sparsity_out(int i) const;
  int nnz_in(int i) const { return sparsity_in(i).nnz(); }
  int nnz_out(int i) const { return sparsity_out(i).nnz(); }

  // Structural dependency of output out's nonzeros (rows) on input in's
  // nonzeros (columns), computed from the graph without evaluating anything.
  Sparsity jac_sparsity(int out, int in) const;

  // ---- evaluation ----
  // Doubles of scratch memory one evaluation needs.
  std::size_t n_work() const;
  Workspace workspace() const;
  // Unchecked fast path: in has n_in() pointers, out n_out(), work n_work() doubles.
  void eval(const double* const* in, double* const* out, double* work) const noexcept;
  // Checked: every span must have exactly nnz_in(i) / nnz_out(i) entries
  // (or be empty for "zeros"/"skip"); throws std::invalid_argument naming the
  // Function and the port. Does not allocate if ws is already sized.
  void eval(std::span<const std::span<const double>> in, std::span<const std::span<double>> out,
            Workspace& ws) const;
  // Convenience for tests and tools (allocates): dense-or-sparse nonzeros per port.
  std::vector<std::vector<double>> operator()(const std::vector<std::vector<double>>& in) const;

  // ---- derivatives (each a new Function with this Function's inputs) ----
  // d out / d in: sparse, numel(out) x numel(in), structural pattern.
  Function jacobian(int out, int in) const;
  Function jacobian(std::string_view out, std::string_view in) const;
  // Gradient of a scalar output: dense column of numel(in).
  Function gradient(int out, int in) const;
  // Hessian of a scalar output with respect to one input: lower triangle.
  Function hessian(int out, int in) const;
  // Hessian of sigma * f + lambda^T g with respect to the concatenation of the
  // inputs in wrt (in that order), lower triangle, as output "hess_lag".
  // f (objective) and g (constraints) are output indices; either may be -1
  // (absent). Inputs: this Function's inputs, then "sigma" (scalar, if f >= 0)
  // and "lambda" (one multiplier per nonzero of g, nnz_out(g), if g >= 0).
  Function lagrangian_hessian(const std::vector<int>& wrt, int objective, int constraints) const;

  // ---- native code ----
  // C source of this Function's program, defining
  //   void <symbol>(const double* const* in, double* const* out, double* work)
  // with the calling convention of eval() (work is unused).
  std::string generate_c(const std::string& symbol) const;
  struct JitOptions {
    std::string compiler = "cc";
    std::string flags = "-O1";
    // Where compiled objects are kept, keyed by a hash of source, compiler and
    // flags. Empty: $BELAY_JIT_CACHE, else $XDG_CACHE_HOME/belay/jit, else ~/.cache/belay/jit.
    std::string cache_dir;
  };
  // A copy of this Function that evaluates through native code: generate_c()
  // compiled by the system C compiler into a shared object and loaded with
  // dlopen (reused from the cache when present). Same results as the
  // interpreter to the last bit (no contraction into FMA). Throws
  // std::runtime_error with the compiler's output if compilation fails.
  Function jit(const JitOptions& options) const;
  Function jit() const { return jit(JitOptions{}); }
  bool is_native() const;

  // ---- introspection ----
  std::size_t n_instructions() const;
  std::size_t n_nodes() const;  // operations (not loads, constants, stores)
  // Readable listing: ports, sizes, instruction count and the instructions.
  std::string dump(bool instructions = true) const;
  const SparseExpr& expr_in(int i) const;
  const SparseExpr& expr_out(int i) const;
  // Symbolic call: substitutes args for the inputs (args[i] has the shape of input i).
  std::vector<SparseExpr> call(const std::vector<SparseExpr>& args) const;

  struct Impl;

 private:
  std::shared_ptr<const Impl> impl_;
};

// ---- free functions on expressions ----
// Jacobian of f (numel(f) entries, column-major) with respect to the symbols x:
// sparse numel(f) x numel(x). Throws if an entry of x is not a distinct symbol.
SparseExpr jacobian(const SparseExpr& f, const SparseExpr& x);
// Gradient of a scalar with respect to symbols x (dense column).
VectorX gradient(const Expr& f, const SparseExpr& x);
// Replaces the symbols in from (a matrix of distinct symbols) by the matching entries of to.
std::vector<Expr> substitute(const std::vector<Expr>& ex, const std::vector<Expr>& from,
                             const std::vector<Expr>& to);

}  // namespace belay::sym
