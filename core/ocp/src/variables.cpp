#include "belay/ocp/variables.hpp"

#include <cmath>
#include <stdexcept>

namespace belay::ocp {

namespace {
std::string list(const std::vector<Component>& c) {
  std::string s;
  for (const auto& x : c) s += (s.empty() ? "" : ", ") + x.name;
  return s.empty() ? "(none)" : s;
}
}  // namespace

int VariableSet::add(std::string name, double lower, double upper, double guess) {
  if (name.empty()) throw std::invalid_argument("ocp::VariableSet: empty component name");
  if (find(name) >= 0)
    throw std::invalid_argument("ocp::VariableSet: duplicate component '" + name + "'");
  if (std::isnan(lower) || std::isnan(upper) || std::isnan(guess))
    throw std::invalid_argument("ocp::VariableSet: component '" + name +
                                "' has a NaN bound or guess");
  if (lower > upper)
    throw std::invalid_argument("ocp::VariableSet: component '" + name + "' has lower bound " +
                                std::to_string(lower) + " > upper bound " + std::to_string(upper));
  components_.push_back({std::move(name), lower, upper, guess});
  return size() - 1;
}

int VariableSet::add_vector(const std::string& base, int n, double lower, double upper,
                            double guess) {
  const int first = size();
  for (int i = 0; i < n; ++i) add(base + "[" + std::to_string(i) + "]", lower, upper, guess);
  return first;
}

int VariableSet::find(std::string_view name) const {
  for (int i = 0; i < size(); ++i)
    if (components_[i].name == name) return i;
  return -1;
}

int VariableSet::index(std::string_view name) const {
  int i = find(name);
  if (i < 0)
    throw std::out_of_range("unknown variable '" + std::string(name) +
                            "'; known: " + list(components_));
  return i;
}

std::vector<int> VariableSet::indices(std::string_view name) const {
  if (int i = find(name); i >= 0) return {i};
  std::vector<int> idx;
  const std::string prefix = std::string(name) + "[";
  for (int i = 0; i < size(); ++i)
    if (components_[i].name.rfind(prefix, 0) == 0) idx.push_back(i);
  if (idx.empty())
    throw std::out_of_range("unknown variable '" + std::string(name) +
                            "'; known: " + list(components_));
  return idx;
}

std::vector<std::string> VariableSet::names() const {
  std::vector<std::string> n;
  for (const auto& c : components_) n.push_back(c.name);
  return n;
}

}  // namespace belay::ocp
