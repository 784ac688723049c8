// Plugin "direct_collocation" (kind "transcription"): belay::transcriptions::DirectCollocation.
#include <belay/plugin/plugin.hpp>

#include "belay/transcriptions/direct_collocation.hpp"

namespace {

using belay::transcriptions::CollocationMethod;

CollocationMethod method_of(const belay::config::Options& o) {
  return o.get<std::string>("method") == "radau" ? CollocationMethod::radau
                                                 : CollocationMethod::hermite_simpson;
}

// The degree is a Radau option: given with hermite_simpson it is a mistake, reported there.
int degree_of(const belay::config::Options& o) {
  if (method_of(o) == CollocationMethod::hermite_simpson && !o.is_default("degree"))
    o.fail("degree", "applies to method radau only (hermite_simpson has no degree)");
  return o.get<int>("degree");
}

belay::config::Schema direct_collocation_schema() {
  using belay::config::Option;
  return {
      Option::enumeration("method", {"hermite_simpson", "radau"})
          .default_value("hermite_simpson")
          .doc("hermite_simpson (separated, midpoint states) or radau (Legendre-Gauss-Radau)"),
      Option::integer("degree").default_value(3).min(1).max(5).doc(
          "Radau collocation points per interval, 1..5 (radau only; 1 = backward Euler)"),
  };
}

// The plugin's class (the convention of plugin.hpp): built from the validated options.
class DirectCollocationPlugin final : public belay::transcriptions::DirectCollocation {
 public:
  explicit DirectCollocationPlugin(const belay::config::Options& o)
      : DirectCollocation(method_of(o), degree_of(o)) {}
  static belay::config::Schema schema() { return direct_collocation_schema(); }
};

}  // namespace

BELAY_PLUGIN(belay::ocp::Transcription, DirectCollocationPlugin, .name = "direct_collocation",
             .version = "1.0.0",
             .doc = "Direct collocation: Hermite-Simpson or Legendre-Gauss-Radau, no integrator",
             .schema = &DirectCollocationPlugin::schema)
