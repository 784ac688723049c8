// belay::transcriptions::MultipleShooting — direct multiple shooting over an ocp::Problem.
//
//   belay::transcriptions::MultipleShooting ms;
//   auto disc = ms.transcribe(problem, std::make_shared<belay::integrators::Rk4>());
//   nlp::StagedProblem& nlp = disc->nlp();          // solve it, then
//   ocp::Trajectories t = disc->trajectories(x);     // read the solution back
//
// Also the plugin "multiple_shooting" of kind "transcription" (no options; the integrator is the
// argument of transcribe()). Built on the transcription kit (kit.hpp), so the layout, bounds,
// guesses, terms, boxes and row order are those of ocp/transcription.hpp, with no inner points;
// what is its own:
//
//   continuity       one block, family "continuity", over z = [x_k, u_k, x_{k+1}, p]:
//                    g = step(f, x_k, u_k, dt_k) - x_{k+1} = 0, instantiated for k = 0..N-1,
//                    the NLP's first N*nx rows. The step is the model's own discrete_step() if it
//                    has one (a Lie-group model), else the integrator's. These rows are explicit
//                    dynamics in the stage structure (nlp/stage_structure.hpp).
//   running costs    integrated over interval k by the same integrator on the augmented ODE
//                    [x' = f, q' = L], q(t_k) = 0, as a cost block of the term's family over the
//                    node's z = [x_k, u_k, p] (nodes < N only).
//   numeric          with a numeric integrator (Integrator::is_numeric(), e.g. CVODES) the
//   integrators      continuity block and the integrated running costs are Functions built from
//                    integrator->step_function() (F(x, u, h), which brings its own derivatives)
//                    composed with the affine map from z to (x, u, h) (h: the constant T/N,
//                    T/N with T a parameter, or the dt control); the running cost's ODE takes
//                    [u, p, s] as its constant controls. Same blocks, rows and layout as above.
//                    If the step has no Hessian, neither has the NLP (nlp::Problem::
//                    has_hessian() false). A model's own discrete_step() still comes first.
//
// Errors (an invalid problem, an integrator missing, a term whose output has the wrong sizes or
// that cannot be built, a box on an unknown variable) are std::invalid_argument naming the cause.
#pragma once

#include <memory>
#include <string>

#include "belay/ocp/transcription.hpp"
#include "belay/transcriptions/kit.hpp"

namespace belay::transcriptions {

// Where each variable is (kit.hpp); multiple shooting has no inner points.
using MultipleShootingLayout = NodeLayout;
using MultipleShootingDiscretization = NodeDiscretization;

class MultipleShooting : public ocp::Transcription {
 public:
  std::string name() const override { return "multiple_shooting"; }
  bool honours_discrete_step() const override { return true; }
  // The integrator is required. Throws std::invalid_argument (see above).
  std::unique_ptr<ocp::Discretization> transcribe(
      const ocp::Problem& problem,
      std::shared_ptr<const ocp::Integrator> integrator) const override;
};

}  // namespace belay::transcriptions
