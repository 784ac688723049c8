#include "belay/ocp/options.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

#include "split.hpp"

namespace belay::ocp {

namespace {

std::string lower_case(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::optional<long long> parse_int(const std::string& t) {
  if (t.empty()) return std::nullopt;
  const char* b = t.data();
  const char* e = t.data() + t.size();
  if (*b == '+') ++b;
  long long v = 0;
  auto [p, ec] = std::from_chars(b, e, v);
  if (ec != std::errc() || p != e) return std::nullopt;
  return v;
}

const char* placement_forms =
    "all, initial, final, intervals, action:NAME (or action:A,B for several), "
    "action:NAME:MODIFIER... with modifiers no_final, first (the first node of each run), "
    "no_initial (not node 0), a node index, or a list "
    "[first, last] of node indices (negatives count from the end, -1 = the final node)";

config::ConfigError placement_error(const config::Node& node, std::string_view key,
                                    const std::string& what) {
  return config::ConfigError(node.location(), std::string(key),
                             what + "; expected " + placement_forms);
}

std::string join_names(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "(none)" : s;
}

}  // namespace

// ---- placement ----------------------------------------------------------------------------------

config::Option placement_option(const std::string& default_at, const std::string& name) {
  config::Option o = config::Option::any(name);
  o.doc(std::string("Nodes the term acts on: ") + placement_forms);
  o.default_value(config::Value(config::Node::scalar(default_at)));
  return o;
}

Placement placement_from(const config::Node& node, std::string_view key) {
  if (node.is_scalar()) {
    const std::string& t = node.text();
    if (!node.quoted())
      if (auto k = parse_int(t))
        return Placement::range(static_cast<int>(*k), static_cast<int>(*k));
    if (t == "all") return Placement::all_nodes();
    if (t == "initial") return Placement::initial();
    if (t == "final") return Placement::final_node();
    if (t == "intervals") return Placement::intervals();
    if (t.rfind("action:", 0) == 0) {
      // action:NAMES[:MODIFIER]...: the modifiers in any order.
      const std::vector<std::string> parts = detail::split(std::string_view(t).substr(7), ':');
      const std::string& names = parts.front();
      const bool valid = !names.empty() && names.front() != ',' && names.back() != ',' &&
                         names.find(",,") == std::string::npos;
      if (!valid) throw placement_error(node, key, "'" + t + "' is not a valid action placement");
      Placement p = Placement::of_action(names, true);
      for (std::size_t i = 1; i < parts.size(); ++i) {
        if (parts[i] == "no_final")
          p.include_final = false;
        else if (parts[i] == "first")
          p.first_of_run = true;
        else if (parts[i] == "no_initial")
          p.skip_initial = true;
        else
          throw placement_error(node, key,
                                "unknown modifier '" + parts[i] + "' in '" + t +
                                    "' (modifiers: no_final, first, no_initial)");
      }
      return p;
    }
    throw placement_error(node, key, "unknown placement '" + t + "'");
  }
  if (node.is_sequence()) {
    if (node.items().size() != 2)
      throw placement_error(
          node, key, "a node range needs 2 indices, got " + std::to_string(node.items().size()));
    int ends[2] = {0, 0};
    for (std::size_t i = 0; i < 2; ++i) {
      const config::Node& item = node.items()[i];
      auto k = item.is_scalar() && !item.quoted() ? parse_int(item.text()) : std::nullopt;
      if (!k || *k < std::numeric_limits<int>::min() || *k > std::numeric_limits<int>::max())
        throw config::ConfigError(
            item.location(), config::index_key(key, i),
            "expected a node index (an integer), got " +
                (item.is_scalar() ? "'" + item.text() + "'" : item.describe()));
      ends[i] = static_cast<int>(*k);
    }
    // Both ends of the same sign must be ordered; mixed signs are checked when resolved.
    if ((ends[0] >= 0) == (ends[1] >= 0) && ends[0] > ends[1])
      throw placement_error(
          node, key,
          "empty node range [" + std::to_string(ends[0]) + ", " + std::to_string(ends[1]) + "]");
    return Placement::range(ends[0], ends[1]);
  }
  throw placement_error(node, key, "got " + node.describe());
}

Placement placement_from(const config::Options& options, std::string_view name) {
  if (!options.has(name)) return Placement::all_nodes();
  const config::Options::Entry& e = options.entry(name);
  if (const auto* n = std::get_if<config::Node>(&e.value)) {
    config::Node node = *n;
    if (!node.location().known()) node.set_location(e.location);
    return placement_from(node, options.path(name));
  }
  if (const auto* s = std::get_if<std::string>(&e.value))
    return placement_from(config::Node::scalar(*s, e.location), options.path(name));
  if (const auto* i = std::get_if<std::int64_t>(&e.value))
    return Placement::range(static_cast<int>(*i), static_cast<int>(*i));
  if (const auto* v = std::get_if<std::vector<std::int64_t>>(&e.value)) {
    config::Node seq = config::Node::sequence({}, e.location);
    for (auto k : *v) seq.push_back(config::Node::scalar(std::to_string(k), e.location));
    return placement_from(seq, options.path(name));
  }
  options.fail(name,
               std::string("expected ") + placement_forms + ", got " + config::describe(e.value));
}

std::string placement_text(const Placement& p) {
  switch (p.where) {
    case Placement::Where::all:
      return "all";
    case Placement::Where::initial:
      return "initial";
    case Placement::Where::final:
      return "final";
    case Placement::Where::intervals:
      return "intervals";
    case Placement::Where::range:
      return "[" + std::to_string(p.first) + ", " + std::to_string(p.last) + "]";
    case Placement::Where::action:
      return "action:" + p.action + (p.include_final ? "" : ":no_final") +
             (p.first_of_run ? ":first" : "") + (p.skip_initial ? ":no_initial" : "");
  }
  return "?";
}

// ---- numbers
// --------------------------------------------------------------------------------------

config::Option numbers_option(const std::string& name) {
  return config::Option::any(name);
}

std::optional<double> parse_number(const config::Node& node) {
  if (!node.is_scalar() || node.quoted()) return std::nullopt;
  std::string t = node.text();
  const std::string l = lower_case(t);
  const double inf = std::numeric_limits<double>::infinity();
  if (l == ".inf" || l == "+.inf" || l == "inf" || l == "+inf" || l == "infinity") return inf;
  if (l == "-.inf" || l == "-inf" || l == "-infinity") return -inf;
  if (l == ".nan" || l == "nan") return std::numeric_limits<double>::quiet_NaN();
  if (!t.empty() && t[0] == '+') t.erase(0, 1);
  if (t.empty()) return std::nullopt;
  double v = 0;
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec != std::errc() || p != t.data() + t.size()) return std::nullopt;
  return v;
}

std::optional<Numbers> numbers_from(const config::Options& options, std::string_view name) {
  if (!options.has(name)) return std::nullopt;
  const config::Options::Entry& e = options.entry(name);
  Numbers out;
  if (const auto* d = std::get_if<double>(&e.value)) {
    out.values = {*d};
    out.scalar = true;
    return out;
  }
  if (const auto* i = std::get_if<std::int64_t>(&e.value)) {
    out.values = {static_cast<double>(*i)};
    out.scalar = true;
    return out;
  }
  if (const auto* v = std::get_if<std::vector<double>>(&e.value)) {
    out.values = *v;
    return out;
  }
  if (const auto* v = std::get_if<std::vector<std::int64_t>>(&e.value)) {
    out.values.assign(v->begin(), v->end());
    return out;
  }
  const auto* n = std::get_if<config::Node>(&e.value);
  if (!n)
    options.fail(name, "expected a number or a list of numbers, got " + config::describe(e.value));
  if (n->is_null()) return std::nullopt;
  const config::Location& where = n->location().known() ? n->location() : e.location;
  if (n->is_scalar()) {
    auto d = parse_number(*n);
    if (!d)
      throw config::ConfigError(where, options.path(name),
                                "expected a number or a list of numbers, got '" + n->text() + "'");
    out.values = {*d};
    out.scalar = true;
    return out;
  }
  if (n->is_sequence()) {
    for (std::size_t i = 0; i < n->items().size(); ++i) {
      const config::Node& item = n->items()[i];
      auto d = parse_number(item);
      if (!d)
        throw config::ConfigError(
            item.location().known() ? item.location() : where,
            config::index_key(options.path(name), i),
            "expected a number, got " +
                (item.is_scalar() ? "'" + item.text() + "'" : item.describe()));
      out.values.push_back(*d);
    }
    return out;
  }
  throw config::ConfigError(where, options.path(name),
                            "expected a number or a list of numbers, got " + n->describe());
}

std::vector<double> Numbers::sized(std::size_t n, const config::Options& options,
                                   std::string_view name, const std::string& what) const {
  if (scalar) return std::vector<double>(n, values.front());
  if (values.size() == n) return values;
  options.fail(name, "wrong size: expected one number or a list of " + std::to_string(n) + " (" +
                         what + "), got " + std::to_string(values.size()) +
                         (values.size() == 1 ? " number" : " numbers"));
}

// ---- variables
// ------------------------------------------------------------------------------------

namespace {
void add_set(std::vector<std::string>& out, const VariableSet* set) {
  if (!set) return;
  for (const auto& n : set->names()) out.push_back(n);
}
}  // namespace

std::string known_variables(const VariableSets& sets, VariableKinds allowed) {
  std::vector<std::string> names;
  if (allowed.states) add_set(names, sets.states);
  if (allowed.controls) add_set(names, sets.controls);
  if (allowed.parameters) add_set(names, sets.parameters);
  if (allowed.dt) names.emplace_back("dt");
  return join_names(names);
}

std::optional<std::vector<StageVariable>> find_variable(std::string_view name,
                                                        const VariableSets& sets,
                                                        VariableKinds allowed) {
  using K = StageVariable::Kind;
  if (name == "dt") {
    if (!allowed.dt) return std::nullopt;
    return std::vector<StageVariable>{{K::dt, 0, "dt"}};
  }
  const std::pair<const VariableSet*, K> order[] = {
      {allowed.states ? sets.states : nullptr, K::state},
      {allowed.controls ? sets.controls : nullptr, K::control},
      {allowed.parameters ? sets.parameters : nullptr, K::parameter}};
  // Exact component names first (in any set), then vector bases.
  for (const auto& [set, kind] : order)
    if (set)
      if (int i = set->find(name); i >= 0)
        return std::vector<StageVariable>{{kind, i, (*set)[i].name}};
  const std::string prefix = std::string(name) + "[";
  for (const auto& [set, kind] : order) {
    if (!set) continue;
    std::vector<StageVariable> out;
    for (int i = 0; i < set->size(); ++i)
      if ((*set)[i].name.rfind(prefix, 0) == 0) out.push_back({kind, i, (*set)[i].name});
    if (!out.empty()) return out;
  }
  return std::nullopt;
}

std::vector<StageVariable> resolve_variables(const std::vector<std::string>& names,
                                             const VariableSets& sets,
                                             const config::Options& options, std::string_view key,
                                             VariableKinds allowed) {
  std::vector<StageVariable> out;
  for (const auto& name : names) {
    auto found = find_variable(name, sets, allowed);
    if (!found) {
      std::string msg = "unknown variable '" + name + "'";
      // Say so when the name exists but is of a kind not allowed here.
      if (find_variable(name, sets)) msg = "variable '" + name + "' cannot be used here";
      options.fail(key, msg + "; known: " + known_variables(sets, allowed));
    }
    for (auto& v : *found) {
      const bool dup = std::any_of(out.begin(), out.end(), [&](const StageVariable& w) {
        return w.kind == v.kind && w.index == v.index;
      });
      if (dup) options.fail(key, "variable '" + v.name + "' is listed twice");
      out.push_back(std::move(v));
    }
  }
  return out;
}

bool available(const Stage& stage, const StageVariable& v) {
  switch (v.kind) {
    case StageVariable::Kind::state:
      return v.index < stage.x.size();
    case StageVariable::Kind::control:
      return v.index < stage.u.size();
    case StageVariable::Kind::parameter:
      return v.index < stage.p.size();
    case StageVariable::Kind::dt:
      return stage.has_controls();
  }
  return false;
}

sym::Expr stage_value(const Stage& stage, const StageVariable& v) {
  if (!available(stage, v))
    throw std::out_of_range(
        "variable '" + v.name + "' does not exist on this stage" +
        (v.kind == StageVariable::Kind::control || v.kind == StageVariable::Kind::dt
             ? std::string(" (the final node has no controls)")
             : std::string()));
  switch (v.kind) {
    case StageVariable::Kind::state:
      return stage.x[v.index];
    case StageVariable::Kind::control:
      return stage.u[v.index];
    case StageVariable::Kind::parameter:
      return stage.p[v.index];
    case StageVariable::Kind::dt:
      return stage.dt;
  }
  return {};
}

}  // namespace belay::ocp
