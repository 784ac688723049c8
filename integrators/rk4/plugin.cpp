// Plugin "rk4" (kind "integrator"): belay::integrators::Rk4.
#include <belay/plugin/plugin.hpp>

#include "belay/integrators/rk4.hpp"

namespace {

class Rk4Plugin final : public belay::integrators::Rk4 {
 public:
  explicit Rk4Plugin(const belay::config::Options& o) : Rk4(o.get<int>("substeps")) {}
};

belay::config::Schema rk4_schema() {
  using belay::config::Option;
  return {
      Option::integer("substeps")
          .default_value(1)
          .min(1)
          .doc("Equal substeps per integration step (>= 1)"),
  };
}

}  // namespace

BELAY_PLUGIN(belay::ocp::Integrator, Rk4Plugin, .name = "rk4", .version = "1.0.0",
             .doc = "Classic fourth-order Runge-Kutta, symbolic, with substeps",
             .schema = &rk4_schema)
