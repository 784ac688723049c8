#include "belay/config/options.hpp"

#include <utility>

#include "belay/config/suggest.hpp"
#include "format.hpp"

namespace belay::config {

Options::Options(std::string path, Location location)
    : path_(std::move(path)), location_(std::move(location)) {}

const Options::Entry* Options::find(std::string_view name) const {
  for (const auto& e : entries_)
    if (e.name == name) return &e;
  return nullptr;
}

bool Options::has(std::string_view name) const {
  return find(name) != nullptr;
}

const Options::Entry& Options::entry(std::string_view name) const {
  if (const Entry* e = find(name)) return *e;
  std::string msg = "no option '" + std::string(name) + "'";
  auto known = names();
  if (known.empty()) {
    msg += " (there are none here)";
  } else {
    msg += did_you_mean(name, known);
    msg += " (present: " + detail::join(known) + ")";
  }
  throw ConfigError(location_, path(name), msg);
}

std::vector<std::string> Options::names() const {
  std::vector<std::string> out;
  out.reserve(entries_.size());
  for (const auto& e : entries_) out.push_back(e.name);
  return out;
}

const Location& Options::location(std::string_view name) const {
  const Entry* e = find(name);
  return e && e->location.known() ? e->location : location_;
}

bool Options::is_default(std::string_view name) const {
  const Entry* e = find(name);
  return e && e->is_default;
}

ConfigError Options::error(std::string_view name, std::string message) const {
  return ConfigError(location(name), path(name), std::move(message));
}

void Options::fail(std::string_view name, std::string message) const {
  throw error(name, std::move(message));
}

void Options::type_mismatch(std::string_view name, std::string_view wanted) const {
  fail(name, "holds " + describe(entry(name).value) + ", not " + std::string(wanted) +
                 " (requested by the program)");
}

Options& Options::set_value(std::string name, Entry entry) {
  for (auto& e : entries_) {
    if (e.name == name) {
      e = std::move(entry);
      return *this;
    }
  }
  entries_.push_back(std::move(entry));
  return *this;
}

Node Options::to_node() const {
  Node n = Node::map(location_);
  for (const auto& e : entries_) n.set(e.name, config::to_node(e.value, e.location), e.location);
  return n;
}

std::string describe(const Value& value) {
  struct V {
    std::string operator()(bool) const { return "a boolean"; }
    std::string operator()(std::int64_t) const { return "an integer"; }
    std::string operator()(double) const { return "a number"; }
    std::string operator()(const std::string&) const { return "a string"; }
    std::string operator()(const std::vector<double>&) const { return "a list of numbers"; }
    std::string operator()(const std::vector<std::int64_t>&) const { return "a list of integers"; }
    std::string operator()(const std::vector<std::string>&) const { return "a list of strings"; }
    std::string operator()(const Interval&) const { return "an interval"; }
    std::string operator()(const Options&) const { return "a map"; }
    std::string operator()(const std::vector<Options>&) const { return "a list of maps"; }
    std::string operator()(const Node&) const { return "a document node"; }
  };
  return std::visit(V{}, value);
}

Node to_node(const Value& value, const Location& location) {
  struct V {
    const Location& loc;
    Node at(Node n) const {
      n.set_location(loc);
      for (auto& item : n.items()) item.set_location(loc);
      return n;
    }
    Node operator()(bool v) const { return at(Node::from(v)); }
    Node operator()(std::int64_t v) const { return at(Node::from(v)); }
    Node operator()(double v) const { return at(Node::from(v)); }
    Node operator()(const std::string& v) const { return at(Node::from(v)); }
    Node operator()(const std::vector<double>& v) const { return at(Node::from(v)); }
    Node operator()(const std::vector<std::int64_t>& v) const {
      Node n = Node::sequence();
      for (auto x : v) n.push_back(Node::from(x));
      return at(std::move(n));
    }
    Node operator()(const std::vector<std::string>& v) const { return at(Node::from(v)); }
    Node operator()(const Interval& v) const {
      return at(Node::sequence({Node::from(v.lower), Node::from(v.upper)}));
    }
    Node operator()(const Options& v) const { return v.to_node(); }
    Node operator()(const std::vector<Options>& v) const {
      Node n = Node::sequence({}, loc);
      for (const auto& o : v) n.push_back(o.to_node());
      return n;
    }
    Node operator()(const Node& v) const { return v; }
  };
  return std::visit(V{location}, value);
}

}  // namespace belay::config
