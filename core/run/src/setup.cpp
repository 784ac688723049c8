#include "belay/run/setup.hpp"

#include <cmath>

#include "belay/config/error.hpp"
#include "belay/config/load.hpp"
#include "belay/config/options.hpp"
#include "belay/run/memory.hpp"
#include "belay/run/phases.hpp"

namespace belay::run {

using config::ConfigError;
using config::Option;
using config::Options;
using config::Schema;

namespace {

// An optional section (solver, integrator) must not demand its plugin name when
// the section itself is absent, so only required sections require it here;
// create() checks the name of a section that is present.
Schema plugin_schema(bool required = true) {
  Option plugin = Option::string("plugin").doc("Name of the plugin");
  if (required) plugin.required();
  return Schema{plugin, Option::any("options").doc(
                            "The plugin's options (validated against its own schema)")};
}

Schema variable_schema() {
  return Schema{Option::real("lower").doc("Lower bound"), Option::real("upper").doc("Upper bound"),
                Option::real("guess").doc("Initial guess at every node")};
}

}  // namespace

Schema problem_schema() {
  Schema horizon{
      Option::integer("intervals").required().min(1).doc("Number of intervals N (N+1 nodes)"),
      Option::enumeration("time", {"fixed", "free", "per_interval"})
          .default_value("fixed")
          .doc("How time is discretised"),
      Option::real("T").min(0).doc("fixed: the horizon [s]; free: its guess"),
      Option::interval("T_bounds").doc("free: bounds of T, T > 0"),
      Option::interval("dt_bounds").doc("per_interval: bounds of every dt, dt > 0"),
      Option::boolean("dt_per_action")
          .default_value(false)
          .doc("per_interval: one dt per schedule span (its intervals share it)"),
      Option::real("dt_guess")
          .doc("per_interval: initial guess of every dt (default: the lower bound)")};
  Schema span{
      Option::string("action").doc("One action"),
      Option::string_vector("actions").doc("A phase: actions in order, each for `intervals`"),
      Option::integer("intervals").required().min(1).doc("Intervals per action"),
      Option::integer("repeat").default_value(1).min(1).doc("How many times the phase repeats")};
  Schema state_guess{Option::real_vector("from").doc("State at the first node"),
                     Option::real_vector("to").doc("State at the last node (linear in between)")};
  Schema control_guess{
      Option::real_vector("value").doc("Controls on every interval"),
      Option::real_vector("from").doc("Controls on the first interval"),
      Option::real_vector("to").doc(
          "Controls at the last node: interval k takes the line's value at node k")};
  Schema guess{Option::map("states", state_guess), Option::map("controls", control_guess),
               Option::boolean("fit_controls")
                   .default_value(false)
                   .doc("Fit the guess's controls to its states: per interval, the controls "
                        "that violate the rows least (run/guess_fit.hpp)"),
               Option::real("fit_margin")
                   .default_value(0.0)
                   .min(0)
                   .max(0.49)
                   .doc("fit_controls: aim the inequality rows this fraction of their range "
                        "inside their bounds")};
  return Schema{Option::map("model", plugin_schema()).required().doc("The model plugin"),
                Option::map("horizon", horizon).required(),
                Option::list("schedule", span).doc("Actions over the intervals, in time order"),
                Option::any("states").doc("Per state: {lower, upper, guess}"),
                Option::any("controls").doc("Per control: {lower, upper, guess}"),
                Option::map("guess", guess),
                Option::any("terms").doc(
                    "Costs and constraints: a list, or a map {name: term} (overlays and --set "
                    "then reach a term by name; a null term is left out)"),
                Option::map("transcription", plugin_schema()).required(),
                Option::map("integrator", plugin_schema(false)),
                Option::map("solver", plugin_schema(false)),
                Option::any("output").doc("Free-form settings of the tools (plots, viewer)")};
}

namespace {

// Applies {name: {lower, upper, guess}} overrides to a variable set.
void apply_variables(const config::Node* node, const std::string& key, ocp::VariableSet& set) {
  if (!node || node->is_null()) return;
  if (!node->is_map())
    throw ConfigError(node->location(), key,
                      "expected a map of variable names, got " + node->describe());
  for (const auto& entry : node->entries()) {
    const std::string path = config::join_key(key, entry.key);
    std::vector<int> idx;
    try {
      idx = set.indices(entry.key);
    } catch (const std::out_of_range& e) {
      throw ConfigError(entry.key_location, path, e.what());
    }
    Options o = config::validate(entry.value, variable_schema(), path);
    for (int i : idx) {
      auto& c = set[i];
      if (o.has("lower")) c.lower = o.get<double>("lower");
      if (o.has("upper")) c.upper = o.get<double>("upper");
      if (o.has("guess")) c.guess = o.get<double>("guess");
      if (c.lower > c.upper)
        throw o.error("lower", "lower bound " + std::to_string(c.lower) + " > upper bound " +
                                   std::to_string(c.upper) + " for '" + c.name + "'");
    }
  }
}

// The terms section: a list (keys terms[i]) or a map of named terms (keys terms.NAME; null
// entries are left out, so that an overlay can remove a term of its base).
std::vector<std::pair<std::string, Options>> term_sections(const config::Node* node) {
  std::vector<std::pair<std::string, Options>> r;
  if (!node || node->is_null()) return r;
  if (node->is_sequence()) {
    for (std::size_t i = 0; i < node->items().size(); ++i) {
      const std::string key = config::index_key("terms", i);
      r.emplace_back(key, config::validate(node->items()[i], plugin_schema(), key));
    }
  } else if (node->is_map()) {
    for (const auto& e : node->entries()) {
      if (e.value.is_null()) continue;
      const std::string key = config::join_key("terms", e.key);
      r.emplace_back(key, config::validate(e.value, plugin_schema(), key));
    }
  } else {
    throw ConfigError(node->location(), "terms",
                      "expected a list of terms or a map {name: term}, got " + node->describe());
  }
  return r;
}

template <class T>
std::shared_ptr<T> create(plugin::Registry& registry, const Options& section,
                          const std::string& role, std::vector<PluginUse>& uses) {
  if (!section.has("plugin"))
    throw section.error("plugin", "missing required key 'plugin' (the name of the " +
                                      std::string(T::plugin_kind) + " plugin)");
  const std::string name = section.get<std::string>("plugin");
  config::Node options =
      section.has("options") ? section.get<config::Node>("options") : config::Node{};
  try {
    const plugin::PluginInfo& info = registry.find(T::plugin_kind, name);
    auto object = registry.create<T>(T::plugin_kind, name, options, section.path("options"));
    uses.push_back({role, info.kind, info.name, info.version, info.path.string()});
    return object;
  } catch (const plugin::PluginError& e) {
    // Unknown plugin, wrong API version, wrong interface: a config error at the plugin's name.
    throw section.error("plugin", e.what());
  }
}

}  // namespace

Setup build_setup(config::Node document, plugin::Registry& registry) {
  if (document.is_map() && document.find("phases"))
    return build_phased_setup(std::move(document), registry);
  Setup s;
  s.config = document;
  const Options top = config::validate(document, problem_schema());

  // Model.
  auto model = create<ocp::Model>(registry, top.get<Options>("model"), "model", s.plugins);
  s.problem = std::make_shared<ocp::Problem>(model);
  ocp::Problem& p = *s.problem;

  // Horizon.
  const Options h = top.get<Options>("horizon");
  ocp::Horizon hz;
  hz.intervals = h.get<int>("intervals");
  const std::string mode = h.get<std::string>("time");
  auto need = [&](const char* key) {
    if (!h.has(key)) throw h.error(key, std::string("required when time is '") + mode + "'");
  };
  if (mode == "fixed") {
    need("T");
    hz.mode = ocp::TimeMode::fixed;
    hz.T = h.get<double>("T");
    if (!(hz.T > 0)) throw h.error("T", "must be > 0");
  } else if (mode == "free") {
    need("T_bounds");
    hz.mode = ocp::TimeMode::free;
    const auto b = h.get<config::Interval>("T_bounds");
    if (!(b.lower > 0)) throw h.error("T_bounds", "the lower bound of T must be > 0");
    hz.T_min = b.lower;
    hz.T_max = b.upper;
    hz.T = h.get_or<double>("T", 0.5 * (b.lower + b.upper));
    if (hz.T < b.lower || hz.T > b.upper) throw h.error("T", "the guess is outside T_bounds");
  } else {
    need("dt_bounds");
    hz.mode = ocp::TimeMode::per_interval;
    const auto b = h.get<config::Interval>("dt_bounds");
    if (!(b.lower > 0)) throw h.error("dt_bounds", "the lower bound of dt must be > 0");
    hz.dt_min = b.lower;
    hz.dt_max = b.upper;
    hz.dt_guess = h.get_or<double>("dt_guess", b.lower);
    hz.dt_per_action = h.get<bool>("dt_per_action");
    if (hz.dt_guess < b.lower || hz.dt_guess > b.upper)
      throw h.error("dt_guess", "outside dt_bounds");
  }
  // Before anything of the horizon's size is allocated (guess, schedule, transcription).
  if (const std::string why = nlp_too_large(
          estimate_nlp(hz, p.states().size(), p.controls().size()), machine_memory_bytes());
      !why.empty())
    throw h.error("intervals", why);
  p.set_horizon(hz);

  // Schedule.
  if (top.has("schedule") && !top.get<std::vector<Options>>("schedule").empty()) {
    ocp::Schedule sched;
    for (const Options& span : top.get<std::vector<Options>>("schedule")) {
      const bool one = span.has("action"), many = span.has("actions");
      if (one == many) throw span.error("action", "give exactly one of 'action' or 'actions'");
      std::vector<std::string> actions =
          one ? std::vector<std::string>{span.get<std::string>("action")}
              : span.get<std::vector<std::string>>("actions");
      if (actions.empty()) throw span.error("actions", "is empty");
      for (int r = 0; r < span.get<int>("repeat"); ++r)
        for (const auto& a : actions) sched.append(a, span.get<int>("intervals"));
    }
    if (sched.intervals() != hz.intervals)
      throw top.error("schedule", "covers " + std::to_string(sched.intervals()) +
                                      " intervals, the horizon has " +
                                      std::to_string(hz.intervals));
    p.set_schedule(sched);
  }

  // Variable overrides.
  apply_variables(document.find("states"), "states", p.states());
  apply_variables(document.find("controls"), "controls", p.controls());

  // Guess.
  if (top.has("guess")) {
    const Options g = top.get<Options>("guess");
    ocp::Guess guess;
    const int nx = p.states().size(), nu = p.controls().size(), n = hz.intervals;
    if (g.has("states")) {
      const Options gs = g.get<Options>("states");
      std::vector<double> from(nx), to;
      for (int i = 0; i < nx; ++i) from[i] = p.states()[i].guess;
      if (gs.has("from")) from = gs.get<std::vector<double>>("from");
      if (static_cast<int>(from.size()) != nx)
        throw gs.error("from", "has " + std::to_string(from.size()) + " entries, the model has " +
                                   std::to_string(nx) + " states");
      to = gs.has("to") ? gs.get<std::vector<double>>("to") : from;
      if (static_cast<int>(to.size()) != nx)
        throw gs.error("to", "has " + std::to_string(to.size()) + " entries, the model has " +
                                 std::to_string(nx) + " states");
      for (int k = 0; k <= n; ++k) {
        std::vector<double> row(nx);
        const double t = static_cast<double>(k) / n;
        for (int i = 0; i < nx; ++i) row[i] = from[i] + t * (to[i] - from[i]);
        guess.x.push_back(row);
      }
    }
    if (g.has("controls")) {
      const Options gc = g.get<Options>("controls");
      auto sized = [&](const char* key) {
        auto v = gc.get<std::vector<double>>(key);
        if (static_cast<int>(v.size()) != nu)
          throw gc.error(key, "has " + std::to_string(v.size()) + " entries, the model has " +
                                  std::to_string(nu) + " controls");
        return v;
      };
      if (gc.has("value") && (gc.has("from") || gc.has("to")))
        throw gc.error("value", "give either 'value' or 'from'/'to'");
      if (gc.has("value")) {
        guess.u.assign(n, sized("value"));
      } else if (gc.has("from")) {
        const auto from = sized("from"), to = gc.has("to") ? sized("to") : from;
        for (int k = 0; k < n; ++k) {
          std::vector<double> row(nu);
          const double t = static_cast<double>(k) / n;  // the line over the nodes, taken at node k
          for (int i = 0; i < nu; ++i) row[i] = from[i] + t * (to[i] - from[i]);
          guess.u.push_back(row);
        }
      }
    }
    p.set_guess(guess);
    s.fit_controls = g.get_or<bool>("fit_controls", false);
    s.fit_margin = g.get_or<double>("fit_margin", 0.0);
    if (s.fit_margin > 0 && !s.fit_controls)
      throw g.error("fit_margin", "needs fit_controls: true");
  }

  // Terms.
  for (const auto& [key, section] : term_sections(document.find("terms"))) {
    auto term = create<ocp::Term>(registry, section, key, s.plugins);
    try {
      (void)term->placement().resolve(hz.intervals, p.schedule());
    } catch (const std::invalid_argument& e) {
      throw section.error("options", e.what());
    }
    p.add_term(term);
  }

  // Transcription, integrator, solver.
  s.transcription = create<ocp::Transcription>(registry, top.get<Options>("transcription"),
                                               "transcription", s.plugins);
  if (model->has_discrete_step() && !s.transcription->honours_discrete_step())
    throw top.get<Options>("transcription")
        .error("plugin", "'" + s.transcription->name() +
                             "' cannot honour the Lie-group step of model '" + model->name() +
                             "' (its option integration: lie_group, or the like): collocation "
                             "writes its defects in the coordinates of x' = f(x, u). Use "
                             "multiple_shooting, or let the model integrate its ODE");
  // Optional sections: present in the document, not merely defaulted by the schema.
  if (document.find("integrator"))
    s.integrator =
        create<ocp::Integrator>(registry, top.get<Options>("integrator"), "integrator", s.plugins);
  if (document.find("solver"))
    s.solver = create<nlp::Solver>(registry, top.get<Options>("solver"), "solver", s.plugins);

  try {
    p.validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(document.location(), "", e.what());
  }
  return s;
}

Setup load_setup(const std::filesystem::path& file, const std::vector<std::string>& overrides,
                 plugin::Registry& registry) {
  config::Node doc = config::load_file(file);
  config::apply_overrides(doc, overrides);
  Setup s = build_setup(std::move(doc), registry);
  s.file = file;
  return s;
}

}  // namespace belay::run
