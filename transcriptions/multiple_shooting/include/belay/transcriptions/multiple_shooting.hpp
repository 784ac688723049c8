// belay::transcriptions::MultipleShooting — direct multiple shooting over an ocp::Problem.
//
//   belay::transcriptions::MultipleShooting ms;
//   auto disc = ms.transcribe(problem, std::make_shared<belay::integrators::Rk4>());
//   nlp::StagedProblem& nlp = disc->nlp();          // solve it, then
//   ocp::Trajectories t = disc->trajectories(x);     // read the solution back
//
// Also the plugin "multiple_shooting" of kind "transcription" (no options; the integrator is the
// argument of transcribe()).
//
// The NLP, for N intervals, nx states, nu model controls and np problem parameters:
//
//   decision vector  [x_0, u_0, x_1, u_1, ..., x_{N-1}, u_{N-1}, x_N, p]
//                    u_k = the model's controls, plus "dt" last when the horizon is
//                    TimeMode::per_interval; p = the problem's parameters ("T" when free).
//                    Variable blocks "x_k", "u_k", "p".
//   dt_k             fixed: T/N (a constant); free: T/N with T the parameter; per_interval: the
//                    dt control of interval k.
//   continuity       one block, family "continuity", over z = [x_k, u_k, x_{k+1}, p]:
//                    g = step(f, x_k, u_k, dt_k) - x_{k+1} = 0, instantiated for k = 0..N-1.
//                    These N*nx rows come first, interval by interval.
//   terms            each ocp::Term, in the order of the problem, traced once per variant (a
//                    node with controls; the final node N, without) on fresh symbols, one block
//                    each over z = [x_k, u_k (nodes < N), p] with the term's stage parameters as
//                    the block parameters, instantiated at each node of its placement (node N
//                    skipped for needs_controls()). Family: term->family(). Rows follow the
//                    continuity rows, term by term, node by node.
//                    A running cost L is integrated over interval k by the same integrator on
//                    the augmented ODE [x' = f, q' = L], q(t_k) = 0, as a separate cost block
//                    of the same family (nodes < N only).
//   numeric          with a numeric integrator (Integrator::is_numeric(), e.g. CVODES) the
//   integrators      continuity block and the integrated running costs are Functions built from
//                    integrator->step_function() (F(x, u, h), which brings its own derivatives)
//                    composed with the affine map from z to (x, u, h) (h: the constant T/N,
//                    T/N with T a parameter, or the dt control); the running cost's ODE takes
//                    [u, p, s] as its constant controls. Same blocks, rows and layout as above.
//                    If the step has no Hessian, neither has the NLP (nlp::Problem::
//                    has_hessian() false). A model's own discrete_step() still comes first.
//                    Boxes set the bounds of the named variable (a state, a control, "dt" or a
//                    parameter; a vector base name covers all its entries) at the term's nodes;
//                    later terms override earlier ones. A control box has no effect at node N.
//   bounds, guess    from the Problem's states(), controls() and parameters(), the horizon's
//                    dt bounds and guess, the Problem's Guess (per node / interval) if given;
//                    then the boxes; finally each guess is clipped into its bounds.
//
// Errors (an invalid problem, an integrator missing, a term whose output has the wrong sizes or
// that cannot be built, a box on an unknown variable) are std::invalid_argument naming the cause.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "belay/nlp/staged.hpp"
#include "belay/ocp/transcription.hpp"

namespace belay::transcriptions {

// Where each variable is in the decision vector of a multiple-shooting NLP.
struct MultipleShootingLayout {
  int intervals = 0;        // N
  int nx = 0;               // states per node
  int nu = 0;               // entries of u_k: the model's controls, plus dt if dt_control
  int nu_model = 0;         // the model's controls
  int np = 0;               // problem parameters
  bool dt_control = false;  // TimeMode::per_interval

  int x(int k) const { return k * (nx + nu); }          // first index of x_k, k = 0..N
  int u(int k) const { return k * (nx + nu) + nx; }     // first index of u_k, k = 0..N-1
  int dt(int k) const { return u(k) + nu_model; }       // dt of interval k (dt_control only)
  int p() const { return intervals * (nx + nu) + nx; }  // first index of the parameters
  int n_var() const { return p() + np; }
};

class MultipleShootingDiscretization final : public ocp::Discretization {
 public:
  MultipleShootingDiscretization(std::unique_ptr<nlp::StagedProblem> nlp,
                                 MultipleShootingLayout layout, ocp::Horizon horizon, int T_index,
                                 std::vector<std::string> state_names,
                                 std::vector<std::string> control_names,
                                 std::vector<std::string> parameter_names);

  nlp::StagedProblem& nlp() override { return *nlp_; }
  const nlp::StagedProblem& nlp() const { return *nlp_; }
  // Throws std::invalid_argument if z does not have n_var() entries.
  ocp::Trajectories trajectories(std::span<const double> z) const override;
  const MultipleShootingLayout& layout() const { return layout_; }

 private:
  std::unique_ptr<nlp::StagedProblem> nlp_;
  MultipleShootingLayout layout_;
  ocp::Horizon horizon_;
  int T_index_;  // index of "T" among the parameters when the horizon is free, else -1
  std::vector<std::string> state_names_, control_names_, parameter_names_;
};

class MultipleShooting : public ocp::Transcription {
 public:
  std::string name() const override { return "multiple_shooting"; }
  // The integrator is required. Throws std::invalid_argument (see above).
  std::unique_ptr<ocp::Discretization> transcribe(
      const ocp::Problem& problem,
      std::shared_ptr<const ocp::Integrator> integrator) const override;
};

}  // namespace belay::transcriptions
