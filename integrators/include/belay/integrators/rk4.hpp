// belay::integrators::Rk4 — the classic fourth-order Runge-Kutta method, per substep:
//
//   k1 = f(x, u), k2 = f(x + h/2 k1, u), k3 = f(x + h/2 k2, u), k4 = f(x + h k3, u)
//   x+ = x + h/6 (k1 + 2 k2 + 2 k3 + k4)
//
// Also the plugin "rk4" of kind "integrator" (option `substeps`, integer >= 1, default 1).
#pragma once

#include "belay/integrators/substeps.hpp"

namespace belay::integrators {

class Rk4 : public SubsteppedIntegrator {
 public:
  explicit Rk4(int substeps = 1) : SubsteppedIntegrator(substeps) {}
  std::string name() const override { return "rk4"; }

 protected:
  sym::VectorX substep(const ocp::Ode& f, const sym::VectorX& x, const sym::VectorX& u,
                       const sym::Expr& h) const override;
};

}  // namespace belay::integrators
