#include "belay/config/node.hpp"

#include <charconv>
#include <cmath>

#include "format.hpp"

namespace belay::config {

Node::Node(Kind kind, Location location) : kind_(kind), location_(std::move(location)) {}

Node Node::null(Location location) {
  return Node(Kind::null, std::move(location));
}

Node Node::scalar(std::string text, Location location, bool quoted) {
  Node n(Kind::scalar, std::move(location));
  n.text_ = std::move(text);
  n.quoted_ = quoted;
  return n;
}

Node Node::sequence() {
  return Node(Kind::sequence);
}

Node Node::sequence(std::vector<Node> items, Location location) {
  Node n(Kind::sequence, std::move(location));
  n.items_ = std::move(items);
  return n;
}

Node Node::map(Location location) {
  return Node(Kind::map, std::move(location));
}

Node Node::from(bool value) {
  return scalar(value ? "true" : "false");
}
Node Node::from(std::int64_t value) {
  return scalar(std::to_string(value));
}
Node Node::from(double value) {
  return scalar(detail::format_yaml_number(value));
}
Node Node::from(std::string value) {
  return scalar(std::move(value), {}, true);
}

Node Node::from(const std::vector<double>& values) {
  Node n = sequence();
  for (double v : values) n.items_.push_back(from(v));
  return n;
}

Node Node::from(const std::vector<std::string>& values) {
  Node n = sequence();
  for (const auto& v : values) n.items_.push_back(from(v));
  return n;
}

Node& Node::push_back(Node item) {
  if (kind_ == Kind::null) kind_ = Kind::sequence;
  items_.push_back(std::move(item));
  return items_.back();
}

const MapEntry* Node::find_entry(std::string_view key) const {
  for (const auto& e : entries_)
    if (e.key == key) return &e;
  return nullptr;
}

const Node* Node::find(std::string_view key) const {
  const MapEntry* e = find_entry(key);
  return e ? &e->value : nullptr;
}

Node* Node::find(std::string_view key) {
  for (auto& e : entries_)
    if (e.key == key) return &e.value;
  return nullptr;
}

Node& Node::set(std::string key, Node value, Location key_location) {
  if (kind_ == Kind::null) kind_ = Kind::map;
  for (auto& e : entries_) {
    if (e.key == key) {
      e.value = std::move(value);
      if (key_location.known()) e.key_location = std::move(key_location);
      return e.value;
    }
  }
  entries_.push_back(MapEntry{std::move(key), std::move(key_location), std::move(value)});
  return entries_.back().value;
}

bool Node::erase(std::string_view key) {
  for (auto it = entries_.begin(); it != entries_.end(); ++it) {
    if (it->key == key) {
      entries_.erase(it);
      return true;
    }
  }
  return false;
}

std::size_t Node::size() const {
  switch (kind_) {
    case Kind::sequence:
      return items_.size();
    case Kind::map:
      return entries_.size();
    default:
      return 0;
  }
}

std::string Node::describe() const {
  switch (kind_) {
    case Kind::null:
      return "nothing (null)";
    case Kind::scalar:
      return quoted_ ? "\"" + text_ + "\"" : "'" + text_ + "'";
    case Kind::sequence:
      return "a list of " + std::to_string(items_.size()) + " items";
    case Kind::map:
      return "a map";
  }
  return "?";
}

bool Node::same_value(const Node& other) const {
  if (kind_ != other.kind_) return false;
  switch (kind_) {
    case Kind::null:
      return true;
    case Kind::scalar:
      return text_ == other.text_ && quoted_ == other.quoted_;
    case Kind::sequence:
      if (items_.size() != other.items_.size()) return false;
      for (std::size_t i = 0; i < items_.size(); ++i)
        if (!items_[i].same_value(other.items_[i])) return false;
      return true;
    case Kind::map:
      if (entries_.size() != other.entries_.size()) return false;
      for (const auto& e : entries_) {
        const Node* o = other.find(e.key);
        if (!o || !e.value.same_value(*o)) return false;
      }
      return true;
  }
  return false;
}

}  // namespace belay::config
