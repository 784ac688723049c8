#include "belay/ocp/integrator.hpp"

#include <stdexcept>

namespace belay::ocp {

sym::Function Integrator::step_function(const Ode& f, int nx, int nu) const {
  const sym::VectorX x = sym::symbols("x", nx), u = sym::symbols("u", nu);
  const sym::Expr h = sym::Expr::symbol("h");
  const sym::VectorX xf = step(f, x, u, h);
  if (xf.size() != nx)
    throw std::invalid_argument(name() + ": the step has " + std::to_string(xf.size()) +
                                " entries for " + std::to_string(nx) + " states");
  return sym::Function("step", {{"x", x}, {"u", u}, {"h", sym::SparseExpr(h)}}, {{"xf", xf}});
}

}  // namespace belay::ocp
