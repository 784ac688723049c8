// belay::integrators — what the explicit integrators share: a number of substeps per step.
#pragma once

#include "belay/ocp/integrator.hpp"

namespace belay::integrators {

// An explicit integrator that splits each step h into `substeps` equal substeps.
class SubsteppedIntegrator : public ocp::Integrator {
 public:
  // Throws std::invalid_argument if substeps < 1.
  explicit SubsteppedIntegrator(int substeps);
  int substeps() const { return substeps_; }

  // Applies substep() `substeps` times with h / substeps. Throws std::invalid_argument if x and
  // f(x, u) differ in size.
  sym::VectorX step(const ocp::Ode& f, const sym::VectorX& x, const sym::VectorX& u,
                    const sym::Expr& h) const final;

 protected:
  // One substep of length h.
  virtual sym::VectorX substep(const ocp::Ode& f, const sym::VectorX& x, const sym::VectorX& u,
                               const sym::Expr& h) const = 0;

 private:
  int substeps_;
};

}  // namespace belay::integrators
