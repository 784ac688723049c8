#include "common.hpp"

namespace belay::terms {

namespace detail {

NamedValues match(const std::vector<std::string>& names, const ocp::Numbers& numbers,
                  const config::Options& options, std::string_view key) {
  NamedValues out;
  if (numbers.scalar || numbers.values.size() == names.size()) {
    out.names = names;
    for (std::size_t i = 0; i < names.size(); ++i)
      out.values.push_back(numbers.values[numbers.scalar ? 0 : i]);
    return out;
  }
  if (names.size() == 1 && numbers.values.size() > 1) {
    for (std::size_t i = 0; i < numbers.values.size(); ++i) {
      out.names.push_back(names[0] + "[" + std::to_string(i) + "]");
      out.values.push_back(numbers.values[i]);
    }
    return out;
  }
  options.fail(
      key,
      "wrong size: " + std::to_string(numbers.values.size()) + " numbers for " +
          std::to_string(names.size()) +
          " variables; give one number, one per variable, or for a single vector variable one per "
          "component");
}

void check_names(const NamedValues& values, const std::vector<std::string>& given_names,
                 const ocp::Stage& stage, const config::Options& options,
                 std::string_view names_key, std::string_view values_key,
                 ocp::VariableKinds allowed) {
  const auto sets = ocp::VariableSets::of(stage);
  if (given_names.size() == 1 && values.names.size() > 1 && values.names[0] != given_names[0]) {
    // A single vector base expanded by the number of values: the sizes must agree.
    auto found = ocp::find_variable(given_names[0], sets, allowed);
    if (!found)
      options.fail(names_key, "unknown variable '" + given_names[0] +
                                  "'; known: " + ocp::known_variables(sets, allowed));
    if (found->size() != values.names.size())
      options.fail(values_key, "wrong size: '" + given_names[0] + "' has " +
                                   std::to_string(found->size()) +
                                   (found->size() == 1 ? " component" : " components") + ", got " +
                                   std::to_string(values.names.size()) + " numbers");
    return;
  }
  (void)ocp::resolve_variables(given_names, sets, options, names_key, allowed);
}

}  // namespace detail
}  // namespace belay::terms
