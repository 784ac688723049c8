// belay::ocp::Integrator — the plugin interface of one integration step.
//
// An integrator builds the step x(t+h) from x(t) under constant controls u,
// symbolically, so that the NLP keeps exact first and second derivatives.
#pragma once

#include <functional>
#include <string>

#include "belay/sym/expr.hpp"

namespace belay::ocp {

// Right-hand side x' = f(x, u).
using Ode = std::function<sym::VectorX(const sym::VectorX& x, const sym::VectorX& u)>;

class Integrator {
 public:
  static constexpr const char* plugin_interface = "belay::ocp::Integrator/1";
  static constexpr const char* plugin_kind = "integrator";

  virtual ~Integrator() = default;
  virtual std::string name() const = 0;
  virtual sym::VectorX step(const Ode& f, const sym::VectorX& x, const sym::VectorX& u,
                            const sym::Expr& h) const = 0;
};

}  // namespace belay::ocp
