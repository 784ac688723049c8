// belay::transcriptions::Trapezoidal — trapezoidal collocation over an ocp::Problem.
//
//   belay::transcriptions::Trapezoidal trap;
//   auto disc = trap.transcribe(problem, nullptr);   // no integrator: the rule is the method
//
// Also the plugin "trapezoidal" of kind "transcription" (no options; an integrator is ignored).
// The simplest collocation (Betts, "Practical Methods for Optimal Control", ch. 4; Kelly, "An
// Introduction to Trajectory Optimization", SIAM Review 2017, sec. 3): second order, no inner
// points, so its NLP has the size of multiple shooting's. Built on the transcription kit
// (kit.hpp): layout, bounds, guesses, terms, boxes and row order are those of
// ocp/transcription.hpp. What is its own:
//
//   defects        family "trapezoidal_defect", over z = [x_k, u_k, x_{k+1}, p]:
//                    x_{k+1} - x_k - h_k/2 (f(x_k, u_k) + f(x_{k+1}, u_k)) = 0,   k = 0..N-1,
//                  the NLP's first N*nx rows. Controls are piecewise constant as in every belay
//                  transcription (u_k on all of interval k, at both ends), not the piecewise
//                  linear controls of Kelly's presentation, so that the same terms mean the same.
//                  Implicit dynamics in the stage structure (they read f at x_{k+1}).
//   running costs  h_k/2 (L(x_k, u_k) + L(x_{k+1}, u_k)) at the stage parameters of node k, a
//                  cost block of the term's family over the interval's z.
//
// A Lie-group model (Model::has_discrete_step()) is refused. Errors are std::invalid_argument
// naming the cause.
#pragma once

#include <memory>
#include <string>

#include "belay/ocp/transcription.hpp"
#include "belay/transcriptions/kit.hpp"

namespace belay::transcriptions {

class Trapezoidal : public ocp::Transcription {
 public:
  std::string name() const override { return "trapezoidal"; }
  // The integrator is not used (may be null). Throws std::invalid_argument (see above).
  std::unique_ptr<ocp::Discretization> transcribe(
      const ocp::Problem& problem,
      std::shared_ptr<const ocp::Integrator> integrator) const override;
};

}  // namespace belay::transcriptions
