// Plugins "euler" and "rk4" (kind "integrator"): belay::integrators::Euler and Rk4, one library.
#include <belay/plugin/plugin.hpp>

#include "belay/integrators/euler.hpp"
#include "belay/integrators/rk4.hpp"

namespace {

/// The one option of both: substeps.
template <class Method>
class Explicit final : public Method {
 public:
  explicit Explicit(const belay::config::Options& o) : Method(o.get<int>("substeps")) {}
};

belay::config::Schema substeps_schema() {
  using belay::config::Option;
  return {
      Option::integer("substeps")
          .default_value(1)
          .min(1)
          .doc("Equal substeps per integration step (>= 1)"),
  };
}

using EulerPlugin = Explicit<belay::integrators::Euler>;
using Rk4Plugin = Explicit<belay::integrators::Rk4>;

}  // namespace

BELAY_PLUGIN(belay::ocp::Integrator, EulerPlugin, .name = "euler", .version = "1.0.0",
             .doc = "Explicit Euler, symbolic, with substeps", .schema = &substeps_schema)
BELAY_PLUGIN(belay::ocp::Integrator, Rk4Plugin, .name = "rk4", .version = "1.0.0",
             .doc = "Classic fourth-order Runge-Kutta, symbolic, with substeps",
             .schema = &substeps_schema)
