// belay::ocp::VariableSet — named scalar components with bounds and guesses.
//
// States, controls and parameters of a problem are each one VariableSet: an
// ordered list of named components. Names are unique within a set; vector
// quantities use indexed names ("q[0]", "q[1]", ...) added by add_vector.
#pragma once

#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace belay::ocp {

inline constexpr double inf = std::numeric_limits<double>::infinity();

struct Component {
  std::string name;
  double lower = -inf;
  double upper = inf;
  double guess = 0.0;
};

class VariableSet {
 public:
  // Throws std::invalid_argument on a duplicate name, lower > upper or NaN.
  int add(std::string name, double lower = -inf, double upper = inf, double guess = 0.0);
  // n components named base[0] .. base[n-1]; returns the index of the first.
  int add_vector(const std::string& base, int n, double lower = -inf, double upper = inf,
                 double guess = 0.0);

  int size() const { return static_cast<int>(components_.size()); }
  bool empty() const { return components_.empty(); }
  const Component& operator[](int i) const { return components_.at(static_cast<std::size_t>(i)); }
  Component& operator[](int i) { return components_.at(static_cast<std::size_t>(i)); }
  // Index of a component, or -1.
  int find(std::string_view name) const;
  // Index of a component; throws std::out_of_range listing the known names.
  int index(std::string_view name) const;
  // Indices of base[0..n-1] if name is a vector base, else {index(name)}.
  std::vector<int> indices(std::string_view name) const;
  std::vector<std::string> names() const;
  const std::vector<Component>& components() const { return components_; }

 private:
  std::vector<Component> components_;
};

}  // namespace belay::ocp
