// Plugin "euler" (kind "integrator"): belay::integrators::Euler.
#include <belay/plugin/plugin.hpp>

#include "belay/integrators/euler.hpp"

namespace {

class EulerPlugin final : public belay::integrators::Euler {
 public:
  explicit EulerPlugin(const belay::config::Options& o) : Euler(o.get<int>("substeps")) {}
};

belay::config::Schema euler_schema() {
  using belay::config::Option;
  return {
      Option::integer("substeps")
          .default_value(1)
          .min(1)
          .doc("Equal substeps per integration step (>= 1)"),
  };
}

}  // namespace

BELAY_PLUGIN(belay::ocp::Integrator, EulerPlugin, .name = "euler", .version = "1.0.0",
             .doc = "Explicit Euler, symbolic, with substeps", .schema = &euler_schema)
