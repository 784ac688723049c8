// belay::nlp::StagedProblem — an NLP assembled from small compiled stage functions.
//
// A transcription never builds one giant expression. It declares a few
// *blocks* — one symbolic stage function each (a continuity constraint, a
// node cost, a contact constraint), written over a short local vector z of
// decision variables and a vector p of numeric parameters — and then
// *instances* of them: which global variables form z at this node, which
// parameter values p holds there, and the bounds of its rows. Every block is
// compiled once, with its exact gradient, Jacobian and Lagrangian Hessian;
// evaluating the NLP gathers z per instance, runs the small programs and
// scatters the results. Sparsity is assembled from the stage patterns, with
// Hessian entries shared by several instances summed into one nonzero.
//
// A block may also be given as a ready sym::Function of (z, p), symbolic or
// numeric (an integrator step with its sensitivities): its derivatives are
// then the Function's own. If such a Function has no Lagrangian Hessian, the
// whole problem has none (has_hessian() false, see problem.hpp).
//
// Evaluation does not allocate; buffers are sized by finalize(). (A numeric
// block may allocate inside its own evaluation.)
//
// Threads. set_threads(n) spreads eval_f, eval_g, eval_jac_g and the stage view's evaluations
// over n threads (instances, or stages, in contiguous chunks, 4 per thread, that the threads take
// in turn: the instances differ in cost; each thread with its own scratch).
// The results are bitwise the serial ones: every sum keeps its serial order (the cost is summed
// over instances after they are evaluated). The gradient and the global Hessian, whose entries
// several instances share, stay serial. Functions allow concurrent evaluation (sym/function.hpp).
//
// Stages. A transcription that knows its stages declares them (declare_stages): which variables
// form x_k and u_k, which are global parameters. finalize() then places every instance in the
// stage it belongs to, and the problem publishes that stage structure (stage_structure.hpp),
// evaluated from the same compiled blocks into dense per-stage matrices; or it says which
// instance does not fit.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "belay/nlp/problem.hpp"
#include "belay/nlp/stage_structure.hpp"
#include "belay/sym/function.hpp"

namespace belay::nlp {

class StagedView;
namespace detail {
class Workers;

// A non-owning reference to a callable f(args...), valid while the callable lives (for the
// duration of one call). The evaluations run several times per solver iteration and must not
// allocate; a std::function holding a lambda with three captures would, at every call.
template <class... Args>
class FnRef {
 public:
  template <class F>
  requires(!std::is_same_v<std::remove_cvref_t<F>, FnRef>)
      FnRef(F&& f)  // NOLINT(google-explicit-constructor): passed like a std::function
      : obj_(const_cast<void*>(static_cast<const void*>(&f))),
        call_([](void* o, Args... a) { (*static_cast<std::remove_reference_t<F>*>(o))(a...); }) {}
  void operator()(Args... a) const { call_(obj_, a...); }

 private:
  void* obj_;
  void (*call_)(void*, Args...);
};
}  // namespace detail

class StagedProblem : public Problem {
 public:
  explicit StagedProblem(int n_var);
  ~StagedProblem() override;
  // Movable (the stage view follows), not copyable, not assignable.
  StagedProblem(StagedProblem&& other) noexcept;
  StagedProblem& operator=(StagedProblem&&) = delete;

  // ---- variables ----
  void set_bounds(int index, double lower, double upper);
  void set_guess(int index, double value);
  void add_variable_block(Block block);

  // ---- stage functions ----
  // z: symbols of the local variables; p: symbols of the parameters (may be
  // empty); cost: a scalar (or a null/0x0 SparseExpr for none); g: constraint
  // rows (or empty). Returns the block's id. family names the term family in
  // breakdowns and constraint blocks (e.g. "continuity", "torque_limits").
  int add_block(std::string family, const sym::VectorX& z, const sym::VectorX& p,
                const sym::Expr* cost, const sym::VectorX& g);
  // A block as a Function: inputs (z, p), dense, of nz and np entries; outputs "cost" (1x1)
  // and/or "g" (a dense column of the block's rows), nothing else. Derivatives used:
  // jacobian(cost or g, z) and, if f.has_hessian(), lagrangian_hessian({z}, cost, g).
  // Throws std::invalid_argument naming the family if the ports do not fit.
  int add_block(std::string family, const sym::Function& f);
  // One use of a block: vars[i] is the global index of z[i]; params fill p;
  // g_lb/g_ub bound the block's rows (sizes must match). Returns the first
  // constraint row of this instance (-1 if the block has no rows).
  int add_instance(int block, std::vector<int> vars, std::vector<double> params = {},
                   std::vector<double> g_lb = {}, std::vector<double> g_ub = {});
  // Appends another problem whole, as one part of a larger NLP (the phases of a multi-phase
  // problem): its variable bounds, guesses and variable blocks at variables var_offset ..
  // var_offset + other.n_var() - 1 of this one, its blocks (their families and the variable
  // blocks' names prefixed by `prefix`) and its instances, whose rows follow this problem's.
  // `other` may be finalized (it is only read). Before finalize(); throws std::out_of_range if
  // other's variables do not fit. Returns the first row of other's rows here. Stages are not
  // carried over: a problem assembled this way declares its own, or has none.
  int append(const StagedProblem& other, int var_offset, const std::string& prefix);
  // Compiles derivatives and assembles the patterns; call once, after the last instance.
  void finalize();

  // ---- stages ----
  // Stage k owns the variables x[k] and u[k] (u empty at the last stage); `parameters` are the
  // global ones. Stages and parameters must partition the variables, else the problem has no
  // stage structure (stage_structure_error() says why). explicit_dynamics: the transcription
  // promises the form F_k - x_{k+1} of its dynamics rows (stage_structure.hpp); finalize() checks
  // it on the sparsity pattern and throws std::logic_error if it does not hold.
  struct StageDeclaration {
    Range x, u;
  };
  void declare_stages(std::vector<StageDeclaration> stages, Range parameters,
                      bool explicit_dynamics);
  StageStructure* stage_structure() override;
  std::string stage_structure_error() const override;

  // Rows per constraint family and number of cost instances per family, in order of first use.
  struct Family {
    std::string name;
    int rows = 0;
    int cost_instances = 0;
  };
  std::vector<Family> families() const;
  int n_blocks() const { return static_cast<int>(blocks_.size()); }
  int n_instances() const { return static_cast<int>(instances_.size()); }

  // ---- native code ----
  // After finalize(): every compiled block function (cost, gradient, rows, Jacobian, Lagrangian
  // Hessian) replaced by its native copy (sym::Function::jit: C from the register program, built
  // by the system compiler, the objects cached on disk and reused). The values stay bitwise the
  // interpreter's, so the iterates of a solve do not change; evaluations get several times
  // faster. Numeric Function blocks (an integrator step) are left as they are. `jobs` compilers
  // run at once. Throws std::runtime_error naming the block if the compiler fails; the problem
  // is then unchanged.
  struct NativeReport {
    int functions = 0;             // Functions now native
    std::size_t instructions = 0;  // their interpreter instructions, in all
    double seconds = 0;            // wall time, compilation or cache lookups included
  };
  NativeReport compile_native(const sym::Function::JitOptions& options, int jobs = 2);
  bool is_native() const;  // some block function is native code (compile_native() has run)

  // ---- nlp::Problem ----
  int set_threads(int n) override;  // 1 .. 64; returns the number used
  // With several threads, a kind of evaluation is split over them only once a serial call of it
  // has taken at least this long (process-wide; default 2e-4 s). Waking the threads costs tens of
  // microseconds, which native code's short evaluations do not repay. 0 splits every call.
  static void set_parallel_threshold(double seconds);
  static double parallel_threshold();
  int n_var() const override { return n_var_; }
  int n_con() const override { return n_con_; }
  void bounds(std::span<double> x_lb, std::span<double> x_ub, std::span<double> g_lb,
              std::span<double> g_ub) const override;
  void initial_guess(std::span<double> x0) const override;
  const Pattern& jacobian_pattern() const override { return jac_; }
  const Pattern& hessian_pattern() const override { return hess_; }
  bool eval_f(std::span<const double> x, double& f) override;
  bool eval_grad_f(std::span<const double> x, std::span<double> grad) override;
  bool eval_g(std::span<const double> x, std::span<double> g) override;
  bool eval_jac_g(std::span<const double> x, std::span<double> values) override;
  bool eval_hessian(std::span<const double> x, double sigma, std::span<const double> lambda,
                    std::span<double> values) override;
  // False if a Function block has no Lagrangian Hessian (known after finalize()).
  bool has_hessian() const override { return has_hessian_; }
  std::vector<Block> variable_blocks() const override { return var_blocks_; }
  std::vector<Block> constraint_blocks() const override;

 private:
  friend class StagedView;
  struct Stage {
    std::string family;
    int nz = 0, np = 0, ng = 0;
    bool has_cost = false;
    sym::Function cost, grad, g, jac, hess;  // compiled by finalize()
    sym::SparseExpr z, p, cost_expr, g_expr;
    // A Function block: cost and g are this Function, evaluated with only one output.
    sym::Function fun;
    bool from_function = false;
    int cost_slot = 0, g_slot = 0;        // output index of the cost and of g in cost / g
    std::vector<int> grad_col;            // local z index of each nonzero of grad
    std::vector<int> jac_row, jac_col;    // local pattern of jac (rows of g, columns of z)
    std::vector<int> hess_row, hess_col;  // local lower-triangle pattern over z
  };
  struct Instance {
    int block;
    std::vector<int> vars;
    std::vector<double> params;
    int row0 = -1;
    std::vector<int> jac_nz;   // global value index of each local Jacobian nonzero
    std::vector<int> hess_nz;  // global value index of each local Hessian nonzero
    // Local off-diagonal entries whose two variables are one global variable:
    // they land on the global diagonal and count twice (H_ij and H_ji).
    std::vector<int> hess_twice;
  };
  // One thread's buffers.
  struct Scratch {
    std::vector<double> z, out, work;
  };
  // One instance's part at x, written to dst (or to the scratch's out if dst is null); returns
  // where. lambda: the instance's own multipliers (hessian only).
  enum class Part { cost, gradient, rows, jacobian, hessian };
  const double* eval_instance(const Instance& in, Part part, std::span<const double> x, Scratch& sc,
                              double* dst = nullptr, double sigma = 0,
                              const double* lambda = nullptr) const;
  // Runs f(t, begin, end) over contiguous chunks of [0, n), each once, t the thread that runs it
  // (a thread may run several; serially if 1 thread).
  // Each kind of call (job) runs serially, timed, until it once takes parallel_threshold() or
  // longer. Results do not depend on the choice (each range writes its own entries).
  enum class Job { f, g, jac_g, stage_values, stage_jacobians, stage_hessians, count };
  void parallel(Job job, int n, detail::FnRef<int, int, int> f);
  int n_threads() const { return static_cast<int>(scratch_.size()); }
  void finalize_function_block(Stage& s);
  void check_finalized(const char* what) const;

  int n_var_;
  int n_con_ = 0;
  bool finalized_ = false;
  bool has_hessian_ = true;
  std::vector<double> x_lb_, x_ub_, x0_, g_lb_, g_ub_;
  std::vector<Block> var_blocks_;
  std::vector<Stage> blocks_;
  std::vector<Instance> instances_;
  Pattern jac_, hess_;
  // scratch per thread, sized by finalize() and set_threads(); the threads beyond the first
  std::vector<Scratch> scratch_;
  std::unique_ptr<detail::Workers> workers_;
  std::vector<double> costs_;  // per instance, for eval_f
  // stages: declared, then placed by finalize()
  std::vector<StageDeclaration> stage_decl_;
  Range stage_params_;
  bool explicit_dynamics_ = false;
  std::unique_ptr<StagedView> view_;
  std::string view_error_ = "the transcription declared no stages";
};

}  // namespace belay::nlp
