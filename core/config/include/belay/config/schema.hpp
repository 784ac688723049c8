// belay::config — typed option schemas and the validation of documents against them.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "belay/config/node.hpp"
#include "belay/config/options.hpp"

namespace belay::config {

class Schema;

/// The type of an option, and of the Value it validates to.
enum class Type {
  boolean,         ///< bool: true / false
  integer,         ///< std::int64_t
  real,            ///< double (integers accepted; .inf, -.inf, .nan)
  string,          ///< std::string (any scalar)
  enumeration,     ///< std::string, one of allowed()
  real_vector,     ///< std::vector<double>, optionally of a fixed size
  integer_vector,  ///< std::vector<std::int64_t>, optionally of a fixed size
  string_vector,   ///< std::vector<std::string>, optionally of a fixed size
  interval,        ///< Interval: [lower, upper] or {min: lower, max: upper}, lower <= upper
  map,             ///< Options, validated against a nested Schema
  list,            ///< std::vector<Options>: a list of maps, each validated against a nested Schema
  any,             ///< Node, unvalidated (e.g. a plugin's options, validated by the plugin later)
};

[[nodiscard]] std::string_view to_string(Type type);

/// One option of a Schema. Built with the static constructors and chained setters:
///
///   Option::real("weight").doc("Weight of the term").default_value(1.0).min(0.0)
///   Option::real_vector("target", 3).required().doc("Target position [m]")
///   Option::enumeration("method", {"rk4", "euler"}).default_value("rk4")
///
/// An option is either required, or has a default, or is optional without a default (then
/// Options::has() tells whether it was given). Bounds (min/max) apply to integers, reals, the
/// elements of numeric vectors and both ends of intervals. Inconsistent specs (min > max, a default
/// of the wrong type or out of bounds, a default on a required option) throw std::invalid_argument
/// when the option is added to a Schema.
class Option {
 public:
  static Option boolean(std::string name);
  static Option integer(std::string name);
  static Option real(std::string name);
  static Option string(std::string name);
  static Option enumeration(std::string name, std::vector<std::string> allowed);
  static Option real_vector(std::string name, std::optional<std::size_t> size = std::nullopt);
  static Option integer_vector(std::string name, std::optional<std::size_t> size = std::nullopt);
  static Option string_vector(std::string name, std::optional<std::size_t> size = std::nullopt);
  static Option interval(std::string name);
  static Option map(std::string name, Schema schema);
  static Option list(std::string name, Schema schema);
  static Option any(std::string name);

  Option& doc(std::string text);
  Option& required(bool value = true);
  Option& min(double value);
  Option& max(double value);
  Option& bounds(double lower, double upper) { return min(lower).max(upper); }
  Option& size(std::size_t n);
  Option& default_value(Value value);
  Option& default_value(const char* value) { return default_value(Value(std::string(value))); }
  template <class T>
  requires std::is_arithmetic_v<T> Option& default_value(T value) {
    if constexpr (std::is_same_v<T, bool>)
      return default_value(Value(value));
    else if constexpr (std::is_integral_v<T>)
      return default_value(Value(static_cast<std::int64_t>(value)));
    else
      return default_value(Value(static_cast<double>(value)));
  }
  Option& default_value(std::initializer_list<double> values) {
    return default_value(Value(std::vector<double>(values)));
  }

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] Type type() const { return type_; }
  [[nodiscard]] const std::string& doc() const { return doc_; }
  [[nodiscard]] bool is_required() const { return required_; }
  [[nodiscard]] const std::optional<Value>& default_value() const { return default_; }
  [[nodiscard]] std::optional<double> min_value() const { return min_; }
  [[nodiscard]] std::optional<double> max_value() const { return max_; }
  [[nodiscard]] std::optional<std::size_t> fixed_size() const { return size_; }
  [[nodiscard]] const std::vector<std::string>& allowed() const { return allowed_; }
  /// The nested schema of a map or list option (nullptr otherwise).
  [[nodiscard]] const Schema* schema() const { return nested_.get(); }

  /// What a value must look like: "a number >= 0", "a list of 3 numbers", "one of 'a', 'b'", ...
  [[nodiscard]] std::string expected() const;

  /// Throws std::invalid_argument if the spec is inconsistent (see class comment).
  void check() const;

 private:
  Option(std::string name, Type type) : name_(std::move(name)), type_(type) {}

  std::string name_;
  Type type_;
  std::string doc_;
  bool required_ = false;
  std::optional<Value> default_;
  std::optional<double> min_, max_;
  std::optional<std::size_t> size_;
  std::vector<std::string> allowed_;
  // Allocated by Option::map/list, which are out of line (in libbelay_config): the control block
  // must not live in a plugin, so that schemas a plugin returned outlive the plugin's library.
  std::shared_ptr<const Schema> nested_;
};

/// An ordered set of options.
///
///   Schema schema{
///     Option::string("greeting").default_value("Hello").doc("First word"),
///     Option::integer("repeat").default_value(1).bounds(1, 10),
///   };
class Schema {
 public:
  Schema() = default;
  Schema(std::initializer_list<Option> options);

  /// Adds an option; throws std::invalid_argument on a duplicate name or an inconsistent spec.
  Schema& add(Option option);

  [[nodiscard]] const Option* find(std::string_view name) const;
  [[nodiscard]] const std::vector<Option>& options() const { return options_; }
  [[nodiscard]] bool empty() const { return options_.empty(); }
  [[nodiscard]] std::vector<std::string> names() const;

  /// Human-readable reference of the options (one per line, nested schemas indented).
  [[nodiscard]] std::string describe(int indent = 0) const;

 private:
  std::vector<Option> options_;
};

/// Validates `node` (a map, or null for "no options") against `schema` and returns the typed
/// options with defaults filled. `path` is the node's key path in the whole config, used in error
/// messages (e.g. "terms[3].options"). Every problem is collected; if there is any, a ConfigError
/// listing them all is thrown (its file()/line()/key() are those of the first). Problems: unknown
/// key, wrong type, wrong vector size, value out of bounds, interval with lower > upper, value not
/// among the allowed ones, missing required key, duplicate key.
[[nodiscard]] Options validate(const Node& node, const Schema& schema, std::string_view path = {});

/// Re-validates options built in code (or validated against another schema).
[[nodiscard]] Options validate(const Options& options, const Schema& schema);

}  // namespace belay::config
