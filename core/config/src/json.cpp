#include "belay/config/json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "format.hpp"

namespace belay::config {

namespace {
nlohmann::json number(double d) {
  if (std::isnan(d)) return "nan";
  if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
  return d;
}
}  // namespace

nlohmann::json to_json(const Node& node) {
  switch (node.kind()) {
    case Node::Kind::null:
      return nullptr;
    case Node::Kind::scalar: {
      if (node.quoted()) return node.text();
      const std::string& t = node.text();
      bool b = false;
      std::int64_t i = 0;
      double d = 0;
      if (detail::is_null_text(t)) return nullptr;
      if (detail::parse_bool(t, b)) return b;
      if (detail::parse_int(t, i)) return i;
      if (detail::parse_real(t, d)) return number(d);
      return t;
    }
    case Node::Kind::sequence: {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& item : node.items()) j.push_back(to_json(item));
      return j;
    }
    case Node::Kind::map: {
      nlohmann::json j = nlohmann::json::object();
      for (const auto& e : node.entries()) j[e.key] = to_json(e.value);
      return j;
    }
  }
  return nullptr;
}

nlohmann::json to_json(const Value& value) {
  struct V {
    nlohmann::json operator()(bool b) const { return b; }
    nlohmann::json operator()(std::int64_t i) const { return i; }
    nlohmann::json operator()(double d) const { return number(d); }
    nlohmann::json operator()(const std::string& s) const { return s; }
    nlohmann::json operator()(const std::vector<double>& v) const {
      nlohmann::json j = nlohmann::json::array();
      for (double d : v) j.push_back(number(d));
      return j;
    }
    nlohmann::json operator()(const std::vector<std::int64_t>& v) const { return v; }
    nlohmann::json operator()(const std::vector<std::string>& v) const { return v; }
    nlohmann::json operator()(const Interval& i) const {
      return nlohmann::json::array({number(i.lower), number(i.upper)});
    }
    nlohmann::json operator()(const Options& o) const { return to_json(o); }
    nlohmann::json operator()(const std::vector<Options>& v) const {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& o : v) j.push_back(to_json(o));
      return j;
    }
    nlohmann::json operator()(const Node& n) const { return to_json(n); }
  };
  return std::visit(V{}, value);
}

nlohmann::json to_json(const Options& options) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& e : options.entries()) j[e.name] = to_json(e.value);
  return j;
}

nlohmann::json to_json(const Schema& schema) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& o : schema.options()) {
    nlohmann::json oj = {{"name", o.name()},
                         {"type", std::string(to_string(o.type()))},
                         {"doc", o.doc()},
                         {"required", o.is_required()},
                         {"expected", o.expected()}};
    if (o.default_value()) oj["default"] = to_json(*o.default_value());
    if (o.min_value()) oj["min"] = number(*o.min_value());
    if (o.max_value()) oj["max"] = number(*o.max_value());
    if (o.fixed_size()) oj["size"] = *o.fixed_size();
    if (!o.allowed().empty()) oj["allowed"] = o.allowed();
    if (o.schema()) oj["options"] = to_json(*o.schema());
    j.push_back(std::move(oj));
  }
  return j;
}

Node from_json(const nlohmann::json& j, const Location& location) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
    case nlohmann::json::value_t::discarded:
      return Node::null(location);
    case nlohmann::json::value_t::boolean:
      return Node::scalar(j.get<bool>() ? "true" : "false", location);
    case nlohmann::json::value_t::number_integer:
      return Node::scalar(std::to_string(j.get<std::int64_t>()), location);
    case nlohmann::json::value_t::number_unsigned:
      return Node::scalar(std::to_string(j.get<std::uint64_t>()), location);
    case nlohmann::json::value_t::number_float:
      return Node::scalar(detail::format_yaml_number(j.get<double>()), location);
    case nlohmann::json::value_t::string: {
      // Non-finite numbers were written as strings; keep them readable as numbers.
      const auto& s = j.get_ref<const std::string&>();
      const bool numeric = s == "inf" || s == "-inf" || s == "nan";
      return Node::scalar(s, location, !numeric);
    }
    case nlohmann::json::value_t::array: {
      Node n = Node::sequence({}, location);
      for (const auto& item : j) n.push_back(from_json(item, location));
      return n;
    }
    case nlohmann::json::value_t::object: {
      Node n = Node::map(location);
      for (const auto& [k, v] : j.items()) n.set(k, from_json(v, location), location);
      return n;
    }
    case nlohmann::json::value_t::binary:
      break;
  }
  return Node::null(location);
}

}  // namespace belay::config
