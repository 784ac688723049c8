// Internal: a stage block of multiple shooting built from a step Function F(x, u, h) -> xf (a
// numeric integrator's, e.g. CVODES), as a Function of the block's (z, p) for
// nlp::StagedProblem.
//
// Each entry of F's inputs w = (x, u, h) is an affine function of one entry of z or of p, or a
// constant: w_k = offset_k + scale_k * (z or p)[index_k]. The block is either
//   continuity: g = F(w(z, p)) - z[next]   (rows of the state after the interval), or
//   quadrature: cost = F(w(z, p))[row]      (a running cost integrated as an extra state).
// Derivatives with respect to z follow by the chain rule from F's (w is affine in z, so no
// second-derivative term of the map appears): J = dF/dw A - B, H = A^T (mu^T d2F/dw2) A with
// mu = lambda (continuity) or sigma e_row (quadrature). Entries of w fed by p are not
// differentiated (StagedProblem needs derivatives with respect to z only).
#pragma once

#include <memory>
#include <vector>

#include "belay/sym/function.hpp"

namespace belay::transcriptions::detail {

struct StepSource {
  enum class From { constant, z, p };
  From from = From::constant;
  int index = 0;
  double scale = 1.0, offset = 0.0;
};

struct StepBlockSpec {
  sym::Function step;               // F(x, u, h) -> xf
  int nz = 0, np = 0;               // sizes of the block's inputs
  std::vector<StepSource> sources;  // one per entry of w = (x, u, h)
  // Continuity: next[r] is the z index subtracted from xf[r]. Quadrature: next empty, cost row.
  std::vector<int> next;
  int row = -1;
};

// The block as a numeric Function with inputs z, p and output "g" (continuity) or "cost".
sym::Function step_block(const std::string& name, StepBlockSpec spec);

}  // namespace belay::transcriptions::detail
