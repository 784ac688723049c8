#include "common.hpp"

namespace belay::terms {

config::Schema StateValue::schema(Which which) {
  using config::Option;
  const bool initial = which == Which::initial;
  config::Schema s;
  s.add(ocp::placement_option(initial ? "initial" : "final"));
  s.add(Option::any("values").required().doc(
      "State values: a list (one per state, or per name of 'variables') or a map {name: value}"));
  s.add(Option::string_vector("variables")
            .doc("Names the list of values is for (default: all states in order)"));
  s.add(
      Option::enumeration("mode", {"equality", "box"})
          .default_value("equality")
          .doc("equality: rows x - value = 0; box: bounds lower = upper = value on the variables"));
  s.add(ocp::family_option(initial ? "initial_state" : "final_state"));
  return s;
}

StateValue::StateValue(Which which, const config::Options& options)
    : TermBase(which == Which::initial ? "initial_state" : "final_state", options) {
  box_ = options.get<std::string>("mode") == "box";
  const config::Options::Entry& e = options.entry("values");
  const auto* node = std::get_if<config::Node>(&e.value);
  if (node && node->is_map()) {
    if (options.has("variables"))
      options.fail("variables", "not allowed when 'values' is a map {name: value}");
    if (node->entries().empty()) options.fail("values", "needs at least one value");
    for (const auto& entry : node->entries()) {
      auto d = ocp::parse_number(entry.value);
      if (!d)
        throw config::ConfigError(
            entry.value.location().known() ? entry.value.location() : entry.key_location,
            config::join_key(options.path("values"), entry.key),
            "expected a number, got " + entry.value.describe());
      values_.names.push_back(entry.key);
      values_.values.push_back(*d);
    }
    return;
  }
  auto numbers = ocp::numbers_from(options, "values");
  if (!numbers) options.fail("values", "expected a list of numbers or a map {name: value}");
  if (options.has("variables")) {
    const auto names = options.get<std::vector<std::string>>("variables");
    if (names.empty()) options.fail("variables", "needs at least one variable");
    values_ = detail::match(names, *numbers, options, "values");
    return;
  }
  // Over all states in order (a single number: for every state).
  positional_ = true;
  values_.values = numbers->values;
  if (box_)
    options.fail("mode",
                 "mode 'box' needs the names of the states: give 'values' as a map {name: value} "
                 "or name them in "
                 "'variables'");
  scalar_ = numbers->scalar;
}

std::vector<ocp::Box> StateValue::boxes() const {
  if (!box_) return {};
  std::vector<ocp::Box> out;
  for (std::size_t i = 0; i < values_.names.size(); ++i)
    out.push_back({values_.names[i], values_.values[i], values_.values[i]});
  return out;
}

ocp::TermOutput StateValue::build(const ocp::Stage& stage) const {
  const ocp::VariableKinds states_only{
      .states = true, .controls = false, .parameters = false, .dt = false};
  ocp::TermOutput out;
  std::vector<ocp::StageVariable> vars;
  std::vector<double> values;
  if (positional_) {
    const int nx = stage.states ? stage.states->size() : static_cast<int>(stage.x.size());
    if (scalar_) {
      values.assign(static_cast<std::size_t>(nx), values_.values.front());
    } else if (static_cast<int>(values_.values.size()) != nx) {
      options_.fail("values",
                    "wrong size: expected " + std::to_string(nx) + " values (one per state: " +
                        ocp::known_variables({stage.states, nullptr, nullptr}, states_only) +
                        "), got " + std::to_string(values_.values.size()));
    } else {
      values = values_.values;
    }
    for (int i = 0; i < nx; ++i)
      vars.push_back(
          {ocp::StageVariable::Kind::state, i, stage.states ? (*stage.states)[i].name : ""});
  } else {
    const auto sets = ocp::VariableSets::of(stage);
    const std::string_view names_key = options_.has("variables") ? "variables" : "values";
    if (!options_.has("variables")) {
      // Map form: each key one name (a vector base gets the value on all its components).
      for (std::size_t i = 0; i < values_.names.size(); ++i) {
        auto found = ocp::find_variable(values_.names[i], sets, states_only);
        if (!found)
          options_.fail(names_key, "unknown state '" + values_.names[i] + "'; the states are: " +
                                       ocp::known_variables(sets, states_only));
        for (auto& v : *found) {
          vars.push_back(v);
          values.push_back(values_.values[i]);
        }
      }
    } else {
      const auto given = options_.get<std::vector<std::string>>("variables");
      detail::check_names(values_, given, stage, options_, "variables", "values", states_only);
      for (std::size_t i = 0; i < values_.names.size(); ++i)
        for (auto& v :
             ocp::resolve_variables({values_.names[i]}, sets, options_, "variables", states_only)) {
          vars.push_back(v);
          values.push_back(values_.values[i]);
        }
    }
    for (std::size_t i = 0; i < vars.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (vars[i].index == vars[j].index)
          options_.fail(names_key, "state '" + vars[i].name + "' is given twice");
  }
  if (box_) return out;  // bounds only
  out.rows.g.resize(static_cast<Eigen::Index>(vars.size()));
  for (std::size_t i = 0; i < vars.size(); ++i) {
    out.rows.g[static_cast<Eigen::Index>(i)] = ocp::stage_value(stage, vars[i]) - values[i];
    out.rows.lower.push_back(0.0);
    out.rows.upper.push_back(0.0);
  }
  return out;
}

}  // namespace belay::terms
