// The run-time plugin: nlp_solver "ipopt". Its options are Ipopt's own, e.g. in a problem file
//
//   solver:
//     plugin: ipopt
//     options: {tol: 1.0e-8, max_iter: 500, mu_strategy: adaptive, print_level: 5}
//
// The schema lists every option this Ipopt registers (type, bounds, allowed values, Ipopt's
// description and default), so a wrong name or value is a config error at its line; what the
// schema cannot express (strict bounds) is checked by Ipopt when the solver is built and reported
// at the option too.
#include <cmath>
#include <memory>
#include <sstream>

#include "belay/ipopt/solver.hpp"
#include "belay/plugin/plugin.hpp"

namespace {

namespace config = belay::config;
namespace nlp = belay::nlp;
using belay::ipopt::OptionInfo;

std::string text(const nlp::OptionValue& v) {
  std::ostringstream s;
  std::visit([&s](const auto& x) { s << x; }, v);
  return s.str();
}

config::Schema ipopt_schema() {
  config::Schema schema;
  for (const OptionInfo& o : belay::ipopt::registered_options()) {
    std::string doc = o.description;
    if (!o.category.empty()) doc += " [" + o.category + "]";
    doc += " (Ipopt default: " + text(o.default_value) + ")";
    switch (o.type) {
      case OptionInfo::Type::real: {
        auto opt = config::Option::real(o.name).doc(doc);
        if (std::isfinite(o.lower)) opt.min(o.lower);
        if (std::isfinite(o.upper)) opt.max(o.upper);
        schema.add(std::move(opt));
        break;
      }
      case OptionInfo::Type::integer: {
        auto opt = config::Option::integer(o.name).doc(doc);
        if (std::isfinite(o.lower)) opt.min(o.lower);
        if (std::isfinite(o.upper)) opt.max(o.upper);
        schema.add(std::move(opt));
        break;
      }
      case OptionInfo::Type::string:
        if (o.valid.size() == 1 && o.valid[0] == "*")
          schema.add(config::Option::string(o.name).doc(doc));
        else
          schema.add(config::Option::enumeration(o.name, o.valid).doc(doc));
        break;
    }
  }
  return schema;
}

class IpoptPlugin final : public belay::ipopt::IpoptSolver {
 public:
  static std::shared_ptr<nlp::Solver> create(const config::Options& options) {
    auto solver = std::make_shared<IpoptSolver>();
    for (const auto& e : options.entries()) {
      nlp::OptionValue value;
      if (const auto* b = std::get_if<bool>(&e.value))
        value = *b;
      else if (const auto* i = std::get_if<std::int64_t>(&e.value))
        value = static_cast<long>(*i);
      else if (const auto* d = std::get_if<double>(&e.value))
        value = *d;
      else if (const auto* s = std::get_if<std::string>(&e.value))
        value = *s;
      else
        options.fail(e.name,
                     "an Ipopt option is a number or a string, not " + config::describe(e.value));
      try {
        solver->set_option(e.name, value);
      } catch (const belay::ipopt::OptionError& error) {
        options.fail(e.name, error.what());
      }
    }
    return solver;
  }
};

}  // namespace

BELAY_PLUGIN(belay::nlp::Solver, IpoptPlugin, .kind = "nlp_solver", .name = "ipopt",
             .version = IPOPT_PLUGIN_VERSION,
             .doc = "Ipopt interior-point NLP solver (exact Hessian)", .schema = &ipopt_schema)
