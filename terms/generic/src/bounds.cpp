#include <cmath>

#include "common.hpp"

namespace belay::terms {

config::Schema Bounds::schema() {
  using config::Option;
  config::Schema s;
  s.add(ocp::placement_option("all"));
  s.add(Option::string_vector("variables")
            .required()
            .doc("Names of states, controls, parameters (T) or dt (or vector bases)"));
  s.add(ocp::numbers_option("lower").doc(
      "Lower bound: a number (for all) or one per variable/component"));
  s.add(ocp::numbers_option("upper").doc(
      "Upper bound: a number (for all) or one per variable/component"));
  s.add(ocp::family_option("bounds"));
  return s;
}

Bounds::Bounds(const config::Options& options) : TermBase("bounds", options) {
  names_ = options.get<std::vector<std::string>>("variables");
  if (names_.empty()) options.fail("variables", "needs at least one variable");
  auto lower = ocp::numbers_from(options, "lower");
  auto upper = ocp::numbers_from(options, "upper");
  if (!lower && !upper) options.fail("variables", "bounds needs 'lower', 'upper' or both");
  // The components are set by the side given as a list (if any); a number is broadcast.
  std::vector<std::string> components = names_;
  if (lower && !lower->scalar)
    components = detail::match(names_, *lower, options, "lower").names;
  else if (upper && !upper->scalar)
    components = detail::match(names_, *upper, options, "upper").names;
  auto side = [&](const std::optional<ocp::Numbers>& n, double absent, std::string_view key) {
    if (!n) return NamedValues{components, std::vector<double>(components.size(), absent)};
    if (n->scalar)
      return NamedValues{components, std::vector<double>(components.size(), n->values.front())};
    NamedValues v = detail::match(names_, *n, options, key);
    if (v.names != components)
      options.fail(key, "wrong size: 'lower' and 'upper' give bounds for different components (" +
                            std::to_string(v.values.size()) + " and " +
                            std::to_string(components.size()) + " numbers)");
    return v;
  };
  const NamedValues lo = side(lower, -ocp::inf, "lower");
  const NamedValues hi = side(upper, ocp::inf, "upper");
  for (std::size_t i = 0; i < lo.names.size(); ++i) {
    if (std::isnan(lo.values[i]) || std::isnan(hi.values[i]))
      options.fail(std::isnan(lo.values[i]) ? "lower" : "upper",
                   "NaN bound for '" + lo.names[i] + "'");
    if (lo.values[i] > hi.values[i])
      options.fail("lower", "lower bound " + std::to_string(lo.values[i]) + " > upper bound " +
                                std::to_string(hi.values[i]) + " for '" + lo.names[i] + "'");
    boxes_.push_back({lo.names[i], lo.values[i], hi.values[i]});
  }
}

ocp::TermOutput Bounds::build(const ocp::Stage& stage) const {
  NamedValues v;
  for (const auto& b : boxes_) {
    v.names.push_back(b.variable);
    v.values.push_back(b.lower);
  }
  detail::check_names(v, names_, stage, options_, "variables",
                      options_.has("lower") ? "lower" : "upper", {});
  return {};
}

}  // namespace belay::terms
