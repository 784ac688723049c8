// belay::config — typed option values, the result of validating a Node against a Schema.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <variant>
#include <vector>

#include "belay/config/error.hpp"
#include "belay/config/node.hpp"

namespace belay::config {

/// A closed interval [lower, upper] (either end may be infinite); lower <= upper is checked when
/// it is validated.
struct Interval {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  friend bool operator==(const Interval&, const Interval&) = default;
};

class Options;

namespace detail {
template <class T>
struct always_false : std::false_type {};
}  // namespace detail

/// Validated, typed options of one map: each option's value (given or default) with where it came
/// from. Nested maps are Options, lists of maps std::vector<Options>, `any` options raw Nodes.
///
///   double w = options.get<double>("weight");
///   auto target = options.get<std::vector<double>>("target");
///   if (options.has("reference")) ...
///   options.fail("target", "has 3 entries but the model has 7 states");   // a ConfigError there
class Options {
 public:
  struct Entry;

  Options() = default;
  /// `path` is the key path of this map in the whole config (e.g. "terms[3].options"), `location`
  /// where the map is.
  explicit Options(std::string path, Location location = {});

  [[nodiscard]] bool has(std::string_view name) const;
  /// The value converted to T; throws ConfigError if there is no such option or it does not hold
  /// a T. T: bool, any integer type (range-checked), float/double (integers convert),
  /// std::string, std::vector<double>, std::vector<std::int64_t>, std::vector<int>,
  /// std::vector<std::string>, Interval, Options, std::vector<Options>, Node.
  template <class T>
  [[nodiscard]] T get(std::string_view name) const;
  /// get<T>(name) if the option is present, `fallback` otherwise.
  template <class T>
  [[nodiscard]] T get_or(std::string_view name, T fallback) const {
    return has(name) ? get<T>(name) : fallback;
  }

  [[nodiscard]] const Entry& entry(std::string_view name) const;  ///< throws if absent
  [[nodiscard]] const Entry* find(std::string_view name) const;
  [[nodiscard]] const std::vector<Entry>& entries() const { return entries_; }
  [[nodiscard]] std::vector<std::string> names() const;
  [[nodiscard]] std::size_t size() const;
  [[nodiscard]] bool empty() const;

  /// Where the option's value came from (for a default: where this map is).
  [[nodiscard]] const Location& location(std::string_view name) const;
  [[nodiscard]] const Location& location() const { return location_; }
  /// True if the option was not given and holds its schema default.
  [[nodiscard]] bool is_default(std::string_view name) const;
  /// Key path of this map, and of one of its options ("terms[3].options.weight").
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] std::string path(std::string_view name) const { return join_key(path_, name); }

  /// A ConfigError located at the option's value (or at this map if it is absent), for semantic
  /// checks done after validation.
  [[nodiscard]] ConfigError error(std::string_view name, std::string message) const;
  [[noreturn]] void fail(std::string_view name, std::string message) const;

  /// Sets or replaces an option (for options built in code).
  template <class V>
  Options& set(std::string name, V&& value, Location location = {}, bool is_default = false);

  /// Back to a document tree (with the locations kept), e.g. to validate it against a schema.
  [[nodiscard]] Node to_node() const;

 private:
  Options& set_value(std::string name, Entry entry);
  [[noreturn]] void type_mismatch(std::string_view name, std::string_view wanted) const;

  std::string path_;
  Location location_;
  std::vector<Entry> entries_;
};

/// The value of one option.
using Value = std::variant<bool, std::int64_t, double, std::string, std::vector<double>,
                           std::vector<std::int64_t>, std::vector<std::string>, Interval, Options,
                           std::vector<Options>, Node>;

/// Name of the alternative a Value holds ("a boolean", "a list of numbers", ...).
[[nodiscard]] std::string describe(const Value& value);
/// Converts a Value to a Node (scalars get their canonical YAML text).
[[nodiscard]] Node to_node(const Value& value, const Location& location = {});

struct Options::Entry {
  std::string name;
  Value value;
  Location location;
  bool is_default = false;
};

// Defined where Entry is complete (clang instantiates vector<Entry>::size() at its first use).
inline std::size_t Options::size() const {
  return entries_.size();
}
inline bool Options::empty() const {
  return entries_.empty();
}

template <class V>
Options& Options::set(std::string name, V&& value, Location location, bool is_default) {
  using D = std::remove_cvref_t<V>;
  Entry e;
  e.is_default = is_default;
  e.name = name;
  e.location = std::move(location);
  if constexpr (std::is_same_v<D, bool>) {
    e.value = value;
  } else if constexpr (std::is_integral_v<D>) {
    e.value = static_cast<std::int64_t>(value);
  } else if constexpr (std::is_floating_point_v<D>) {
    e.value = static_cast<double>(value);
  } else if constexpr (std::is_convertible_v<V, std::string>) {
    e.value = std::string(std::forward<V>(value));
  } else if constexpr (std::is_same_v<D, std::vector<int>>) {
    e.value = std::vector<std::int64_t>(value.begin(), value.end());
  } else {
    e.value = Value(std::forward<V>(value));
  }
  return set_value(std::move(name), std::move(e));
}

template <class T>
T Options::get(std::string_view name) const {
  const Value& v = entry(name).value;
  if constexpr (std::is_same_v<T, bool>) {
    if (const auto* p = std::get_if<bool>(&v)) return *p;
    type_mismatch(name, "a boolean");
  } else if constexpr (std::is_integral_v<T>) {
    if (const auto* p = std::get_if<std::int64_t>(&v)) {
      if (*p < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
          (*p > 0 && static_cast<std::uint64_t>(*p) >
                         static_cast<std::uint64_t>(std::numeric_limits<T>::max())))
        fail(name, "value " + std::to_string(*p) + " does not fit the requested integer type");
      return static_cast<T>(*p);
    }
    type_mismatch(name, "an integer");
  } else if constexpr (std::is_floating_point_v<T>) {
    if (const auto* p = std::get_if<double>(&v)) return static_cast<T>(*p);
    if (const auto* p = std::get_if<std::int64_t>(&v)) return static_cast<T>(*p);
    type_mismatch(name, "a number");
  } else if constexpr (std::is_same_v<T, std::vector<double>>) {
    if (const auto* p = std::get_if<std::vector<double>>(&v)) return *p;
    if (const auto* p = std::get_if<std::vector<std::int64_t>>(&v))
      return std::vector<double>(p->begin(), p->end());
    type_mismatch(name, "a list of numbers");
  } else if constexpr (std::is_same_v<T, std::vector<int>>) {
    if (const auto* p = std::get_if<std::vector<std::int64_t>>(&v)) {
      std::vector<int> out;
      for (auto x : *p) {
        if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
          fail(name, "value " + std::to_string(x) + " does not fit an int");
        out.push_back(static_cast<int>(x));
      }
      return out;
    }
    type_mismatch(name, "a list of integers");
  } else if constexpr (std::is_same_v<T, std::vector<std::int64_t>> ||
                       std::is_same_v<T, std::vector<std::string>> ||
                       std::is_same_v<T, std::string> || std::is_same_v<T, Interval> ||
                       std::is_same_v<T, Options> || std::is_same_v<T, std::vector<Options>> ||
                       std::is_same_v<T, Node>) {
    if (const auto* p = std::get_if<T>(&v)) return *p;
    type_mismatch(name, describe(Value(T{})));
  } else {
    static_assert(detail::always_false<T>::value, "Options::get: unsupported type");
  }
}

}  // namespace belay::config
