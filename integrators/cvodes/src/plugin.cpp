// Plugin "cvodes" (kind "integrator"): belay::integrators::Cvodes.
#include <belay/plugin/plugin.hpp>

#include "belay/integrators/cvodes.hpp"

namespace {

using belay::integrators::CvodesOptions;

CvodesOptions options_of(const belay::config::Options& o) {
  CvodesOptions c;
  c.method = o.get<std::string>("method") == "adams" ? CvodesOptions::Method::adams
                                                     : CvodesOptions::Method::bdf;
  c.reltol = o.get<double>("reltol");
  c.abstol = o.get<double>("abstol");
  c.max_steps = o.get<int>("max_steps");
  c.hessian = o.get<std::string>("hessian") == "limited_memory"
                  ? CvodesOptions::Hessian::limited_memory
                  : CvodesOptions::Hessian::exact;
  return c;
}

belay::config::Schema cvodes_schema() {
  using belay::config::Option;
  const CvodesOptions d;
  return {
      Option::enumeration("method", {"bdf", "adams"})
          .default_value("bdf")
          .doc("Linear multistep method: bdf (stiff) or adams (non-stiff)"),
      Option::real("reltol")
          .default_value(d.reltol)
          .bounds(1e-16, 1e-2)
          .doc("Relative tolerance of states and sensitivities"),
      Option::real("abstol")
          .default_value(d.abstol)
          .bounds(1e-16, 1e-2)
          .doc("Absolute tolerance of states and sensitivities"),
      Option::integer("max_steps")
          .default_value(static_cast<int>(d.max_steps))
          .min(1)
          .doc("Internal steps per interval before the step fails"),
      Option::enumeration("hessian", {"exact", "limited_memory"})
          .default_value("exact")
          .doc("exact: second-order sensitivities; limited_memory: none, the NLP solver "
               "approximates the Hessian (Ipopt: L-BFGS)"),
  };
}

// The plugin's class (the convention of plugin.hpp): built from the validated options.
class CvodesPlugin final : public belay::integrators::Cvodes {
 public:
  explicit CvodesPlugin(const belay::config::Options& o) : Cvodes(options_of(o)) {}
  static belay::config::Schema schema() { return cvodes_schema(); }
};

}  // namespace

BELAY_PLUGIN(belay::ocp::Integrator, CvodesPlugin, .name = "cvodes", .version = "1.0.0",
             .doc = "SUNDIALS CVODES (BDF or Adams) with exact forward sensitivities",
             .schema = &CvodesPlugin::schema)
