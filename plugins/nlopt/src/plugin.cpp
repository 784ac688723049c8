// The run-time plugin: nlp_solver "nlopt", e.g. in a problem file
//
//   solver:
//     plugin: nlopt
//     options: {algorithm: slsqp, ftol_rel: 1.0e-12, maxeval: 2000}
//
// The schema is belay::nlopt::option_infos() (types, bounds, choices, defaults), so a wrong name or
// value is a config error at its line.
#include <cmath>
#include <memory>

#include "belay/nlopt/solver.hpp"
#include "belay/plugin/plugin.hpp"

namespace {

namespace config = belay::config;
namespace nlp = belay::nlp;
using belay::nlopt::OptionInfo;

config::Schema nlopt_schema() {
  config::Schema schema;
  for (const OptionInfo& o : belay::nlopt::option_infos()) {
    switch (o.type) {
      case OptionInfo::Type::real: {
        auto opt = config::Option::real(o.name)
                       .doc(o.description)
                       .default_value(std::get<double>(o.default_value));
        if (std::isfinite(o.lower)) opt.min(o.lower);
        if (std::isfinite(o.upper)) opt.max(o.upper);
        schema.add(std::move(opt));
        break;
      }
      case OptionInfo::Type::integer: {
        auto opt = config::Option::integer(o.name)
                       .doc(o.description)
                       .default_value(std::get<long>(o.default_value));
        if (std::isfinite(o.lower)) opt.min(o.lower);
        if (std::isfinite(o.upper)) opt.max(o.upper);
        schema.add(std::move(opt));
        break;
      }
      case OptionInfo::Type::choice:
        schema.add(config::Option::enumeration(o.name, o.valid)
                       .doc(o.description)
                       .default_value(std::get<std::string>(o.default_value)));
        break;
    }
  }
  return schema;
}

class NloptPlugin final : public belay::nlopt::NloptSolver {
 public:
  static std::shared_ptr<nlp::Solver> create(const config::Options& options) {
    auto solver = std::make_shared<NloptSolver>();
    for (const auto& e : options.entries()) {
      nlp::OptionValue value;
      if (const auto* i = std::get_if<std::int64_t>(&e.value))
        value = static_cast<long>(*i);
      else if (const auto* d = std::get_if<double>(&e.value))
        value = *d;
      else if (const auto* s = std::get_if<std::string>(&e.value))
        value = *s;
      else
        options.fail(e.name,
                     "an NLopt option is a number or a name, not " + config::describe(e.value));
      try {
        solver->set_option(e.name, value);
      } catch (const belay::nlopt::OptionError& error) {
        options.fail(e.name, error.what());
      }
    }
    return solver;
  }
};

}  // namespace

BELAY_PLUGIN(belay::nlp::Solver, NloptPlugin, .kind = "nlp_solver", .name = "nlopt",
             .version = NLOPT_PLUGIN_VERSION,
             .doc = "NLopt SLSQP / AUGLAG (dense, quasi-Newton; small problems)",
             .schema = &nlopt_schema)
