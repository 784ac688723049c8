#include "common.hpp"

namespace belay::terms {

config::Schema MinTime::schema() {
  using config::Option;
  config::Schema s;
  s.add(ocp::placement_option("intervals")
            .doc("Nodes the term acts on (default: intervals for mode dt, initial for mode T)"));
  s.add(Option::real("weight").default_value(1.0).doc("Weight of the duration"));
  s.add(Option::enumeration("mode", {"dt", "T"})
            .default_value("dt")
            .doc("dt: weight * dt at each node (the sum is T); T: weight * T once (free horizon)"));
  s.add(ocp::family_option("min_time"));
  return s;
}

MinTime::MinTime(const config::Options& options) : TermBase("min_time", options) {
  weight_ = options.get<double>("weight");
  use_T_ = options.get<std::string>("mode") == "T";
  if (use_T_) {
    if (options.is_default("at")) placement_ = ocp::Placement::initial();
    const auto w = placement_.where;
    const bool single = w == ocp::Placement::Where::initial || w == ocp::Placement::Where::final ||
                        (w == ocp::Placement::Where::range && placement_.first == placement_.last);
    if (!single)
      options.fail("at",
                   "mode T adds weight * T at each node: place it on one node (initial, final or "
                   "[k, k]), not " +
                       placement_.str());
  } else {
    needs_controls_ = true;
  }
}

ocp::TermOutput MinTime::build(const ocp::Stage& stage) const {
  ocp::TermOutput out;
  if (use_T_) {
    const int i = stage.parameters ? stage.parameters->find("T") : -1;
    if (i < 0)
      options_.fail(
          "mode",
          "mode T needs a free horizon (the parameter 'T'); the problem's parameters are: " +
              ocp::known_variables(
                  {nullptr, nullptr, stage.parameters},
                  {.states = false, .controls = false, .parameters = true, .dt = false}));
    out.has_cost = true;
    out.cost = weight_ * stage.p[i];
    return out;
  }
  if (!stage.has_controls()) return out;
  out.has_cost = true;
  out.cost = weight_ * stage.dt;
  return out;
}

}  // namespace belay::terms
