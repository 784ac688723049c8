// belay::ocp::Model — the plugin interface of a dynamic system.
//
// A model declares its states and controls (names, default bounds and
// guesses) and gives its continuous dynamics x' = f(x, u) as an expression:
// it is traced once with symbols, so integrators and transcriptions get exact
// derivatives. A model may also expose named quantities of (x, u) — a frame
// position, an energy, an inverse-dynamics residual — that terms use by name.
//
// A model is immutable once built (shareable between problems and threads);
// any workspace it needs lives in the expressions it returns.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "belay/ocp/variables.hpp"
#include "belay/ocp/visual.hpp"
#include "belay/sym/expr.hpp"

namespace belay::ocp {

class Model {
 public:
  static constexpr const char* plugin_interface = "belay::ocp::Model/2";
  static constexpr const char* plugin_kind = "model";

  virtual ~Model() = default;
  virtual std::string name() const = 0;
  virtual VariableSet states() const = 0;
  virtual VariableSet controls() const = 0;
  // x' = f(x, u); x and u have the sizes of states() and controls().
  virtual sym::VectorX dynamics(const sym::VectorX& x, const sym::VectorX& u) const = 0;

  // A model whose configuration lives on a Lie group may step an interval itself, x_{k+1} of
  // (x_k, u_k, h). has_discrete_step() says so, once and for all: a transcription that steps
  // intervals (multiple shooting) then calls discrete_step() instead of its integrator, and one
  // that cannot honour it (collocation, whose defects are written in coordinates) refuses the
  // model (ocp/transcription.hpp). By default a model has none: discrete_step() returns nullopt
  // and dynamics() is integrated.
  virtual bool has_discrete_step() const { return false; }
  virtual std::optional<sym::VectorX> discrete_step(const sym::VectorX& /*x*/,
                                                    const sym::VectorX& /*u*/,
                                                    const sym::Expr& /*h*/) const {
    return std::nullopt;
  }

  // Named quantities of (x, u) for terms; e.g. "energy". Empty by default.
  virtual std::vector<std::string> quantities() const { return {}; }
  // Throws std::out_of_range listing quantities() for an unknown name.
  virtual sym::VectorX quantity(std::string_view name, const sym::VectorX& x,
                                const sym::VectorX& u) const;

  // ---- what a viewer draws ----------------------------------------------------------------
  // A model with a body publishes how to draw it (its URDF, named contacts and points, and which
  // states hold the configuration; see visual.hpp). core/run writes it into result.json, so
  // that belay view needs neither this model's library nor its plugin name. nullopt (the
  // default): nothing to draw, the viewer shows the plots only.
  virtual std::optional<ModelVisual> visual() const { return std::nullopt; }
};

}  // namespace belay::ocp
