#include "belay/ocp/horizon.hpp"

#include <cmath>
#include <stdexcept>

namespace belay::ocp {

void Horizon::validate() const {
  auto fail = [](const std::string& why) { throw std::invalid_argument("horizon: " + why); };
  if (intervals < 1) fail("needs at least one interval, got " + std::to_string(intervals));
  switch (mode) {
    case TimeMode::fixed:
      if (!(T > 0) || !std::isfinite(T)) fail("fixed T must be positive and finite");
      break;
    case TimeMode::free:
      if (!(T_min > 0)) fail("free T needs T_min > 0 (T > 0)");
      if (T_min > T_max) fail("T_min > T_max");
      if (T < T_min || T > T_max) fail("the guess T is outside [T_min, T_max]");
      break;
    case TimeMode::per_interval:
      if (!(dt_min > 0)) fail("per-interval dt needs dt_min > 0");
      if (dt_min > dt_max) fail("dt_min > dt_max");
      if (dt_guess < dt_min || dt_guess > dt_max) fail("the dt guess is outside [dt_min, dt_max]");
      break;
  }
}

void Schedule::append(std::string action, int n_intervals) {
  if (action.empty()) throw std::invalid_argument("schedule: empty action name");
  if (n_intervals < 1)
    throw std::invalid_argument("schedule: action '" + action + "' needs at least one interval");
  spans_.push_back({std::move(action), intervals(), n_intervals});
}

int Schedule::intervals() const {
  return spans_.empty() ? 0 : spans_.back().first_interval + spans_.back().n_intervals;
}

std::vector<std::string> Schedule::actions() const {
  std::vector<std::string> a;
  for (const auto& s : spans_) {
    bool seen = false;
    for (const auto& n : a) seen |= n == s.action;
    if (!seen) a.push_back(s.action);
  }
  return a;
}

std::vector<int> Schedule::nodes_of(const std::string& action, bool include_final,
                                    int n_intervals) const {
  std::vector<int> nodes;
  for (const auto& s : spans_) {
    if (s.action != action) continue;
    for (int k = s.first_interval; k < s.first_interval + s.n_intervals; ++k) nodes.push_back(k);
    if (include_final && s.first_interval + s.n_intervals == n_intervals)
      nodes.push_back(n_intervals);
  }
  return nodes;
}

const std::string& Schedule::action_at(int interval) const {
  static const std::string none;
  for (const auto& s : spans_)
    if (interval >= s.first_interval && interval < s.first_interval + s.n_intervals)
      return s.action;
  return none;
}

}  // namespace belay::ocp
