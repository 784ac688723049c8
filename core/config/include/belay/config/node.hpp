// belay::config — a YAML document tree in which every value knows where it came from.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "belay/config/error.hpp"

namespace belay::config {

struct MapEntry;

/// A config value: null, scalar (kept as text, typed only when validated against a Schema),
/// sequence or map (insertion-ordered). Every node, and every map key, carries the Location it
/// was read from, so that errors found long after loading (after merging base files and
/// command-line overrides) still point at the right file, line and column.
class Node {
 public:
  enum class Kind { null, scalar, sequence, map };

  Node() = default;  ///< null
  explicit Node(Kind kind, Location location = {});

  [[nodiscard]] static Node null(Location location = {});
  /// A scalar from its text. `quoted` scalars ("3", 'true') are strings, never numbers or booleans.
  [[nodiscard]] static Node scalar(std::string text, Location location = {}, bool quoted = false);
  // Two overloads, not a default `items = {}`: clang instantiates that argument's destructor while
  // MapEntry is still incomplete (the libFuzzer build uses clang).
  [[nodiscard]] static Node sequence();
  [[nodiscard]] static Node sequence(std::vector<Node> items, Location location = {});
  [[nodiscard]] static Node map(Location location = {});
  /// Values built in code: the text is what YAML would parse back to the same value.
  [[nodiscard]] static Node from(bool value);
  [[nodiscard]] static Node from(int value);
  [[nodiscard]] static Node from(std::int64_t value);
  [[nodiscard]] static Node from(double value);
  [[nodiscard]] static Node from(std::string value);  ///< a quoted (string) scalar
  [[nodiscard]] static Node from(const char* value);
  [[nodiscard]] static Node from(const std::vector<double>& values);
  [[nodiscard]] static Node from(const std::vector<std::string>& values);

  [[nodiscard]] Kind kind() const { return kind_; }
  [[nodiscard]] bool is_null() const { return kind_ == Kind::null; }
  [[nodiscard]] bool is_scalar() const { return kind_ == Kind::scalar; }
  [[nodiscard]] bool is_sequence() const { return kind_ == Kind::sequence; }
  [[nodiscard]] bool is_map() const { return kind_ == Kind::map; }

  [[nodiscard]] const Location& location() const { return location_; }
  void set_location(Location location) { location_ = std::move(location); }

  /// Scalar text (empty for non-scalars).
  [[nodiscard]] const std::string& text() const { return text_; }
  [[nodiscard]] bool quoted() const { return quoted_; }

  /// Sequence items (empty for non-sequences).
  [[nodiscard]] const std::vector<Node>& items() const { return items_; }
  [[nodiscard]] std::vector<Node>& items() { return items_; }
  /// Appends to a sequence (a null node becomes an empty sequence first).
  Node& push_back(Node item);

  /// Map entries in document order (empty for non-maps).
  [[nodiscard]] const std::vector<MapEntry>& entries() const { return entries_; }
  [[nodiscard]] std::vector<MapEntry>& entries() { return entries_; }
  [[nodiscard]] const Node* find(std::string_view key) const;
  [[nodiscard]] Node* find(std::string_view key);
  [[nodiscard]] const MapEntry* find_entry(std::string_view key) const;
  /// Sets (replacing) or appends a map entry; a null node becomes an empty map first.
  Node& set(std::string key, Node value, Location key_location = {});
  bool erase(std::string_view key);

  /// Items of a sequence, entries of a map, 0 otherwise.
  [[nodiscard]] std::size_t size() const;

  /// "null", "a scalar", "a list", "a map" — for error messages.
  [[nodiscard]] std::string describe() const;

  /// Structural equality (values only, locations ignored).
  [[nodiscard]] bool same_value(const Node& other) const;

 private:
  Kind kind_ = Kind::null;
  Location location_;
  std::string text_;
  bool quoted_ = false;
  std::vector<Node> items_;
  std::vector<MapEntry> entries_;
};

struct MapEntry {
  std::string key;
  Location key_location;
  Node value;
};

// Defined here, where MapEntry is complete: clang instantiates Node's destructor (hence
// ~vector<MapEntry>) for a Node returned by a function defined inside the class.
inline Node Node::from(int value) {
  return from(static_cast<std::int64_t>(value));
}
inline Node Node::from(const char* value) {
  return from(std::string(value));
}

}  // namespace belay::config
