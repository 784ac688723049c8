// belay::integrators::Euler — explicit (forward) Euler: x+ = x + h f(x, u), per substep.
//
//   auto euler = std::make_shared<belay::integrators::Euler>(4);   // 4 substeps per step
//
// Also the plugin "euler" of kind "integrator" (option `substeps`, integer >= 1, default 1).
#pragma once

#include "belay/integrators/substeps.hpp"

namespace belay::integrators {

class Euler : public SubsteppedIntegrator {
 public:
  explicit Euler(int substeps = 1) : SubsteppedIntegrator(substeps) {}
  std::string name() const override { return "euler"; }

 protected:
  sym::VectorX substep(const ocp::Ode& f, const sym::VectorX& x, const sym::VectorX& u,
                       const sym::Expr& h) const override;
};

}  // namespace belay::integrators
