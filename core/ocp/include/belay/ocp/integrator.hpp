// belay::ocp::Integrator — the plugin interface of one integration step.
//
// An integrator builds the step x(t+h) from x(t) under constant controls u.
// A symbolic integrator (Euler, RK4) builds it as expressions, step(), so
// that the NLP keeps exact first and second derivatives through core/sym.
// A numeric integrator (CVODES) cannot: is_numeric() is true, step() throws,
// and step_function() returns a numeric sym::Function that brings its own
// derivatives (sensitivities). Transcriptions that step intervals use
// step_function() for numeric integrators.
#pragma once

#include <functional>
#include <string>

#include "belay/sym/expr.hpp"
#include "belay/sym/function.hpp"

namespace belay::ocp {

// Right-hand side x' = f(x, u).
using Ode = std::function<sym::VectorX(const sym::VectorX& x, const sym::VectorX& u)>;

class Integrator {
 public:
  static constexpr const char* plugin_interface = "belay::ocp::Integrator/2";
  static constexpr const char* plugin_kind = "integrator";

  virtual ~Integrator() = default;
  virtual std::string name() const = 0;
  virtual sym::VectorX step(const Ode& f, const sym::VectorX& x, const sym::VectorX& u,
                            const sym::Expr& h) const = 0;

  // True if the step exists only as a numeric Function (step_function()).
  virtual bool is_numeric() const { return false; }
  // The step as a Function named "step": inputs "x" (nx), "u" (nu), "h" (1), output "xf" (nx),
  // all dense columns; f is called on symbols of those sizes. The default traces step() into a
  // symbolic Function. Derivatives are whatever the Function provides (Function::has_hessian()
  // says whether there are second ones). Throws std::invalid_argument if f does not return nx
  // entries.
  virtual sym::Function step_function(const Ode& f, int nx, int nu) const;
};

}  // namespace belay::ocp
