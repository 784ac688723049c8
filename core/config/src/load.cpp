#include "belay/config/load.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>

#include "format.hpp"

namespace belay::config {

namespace {

Location at(const YAML::Mark& mark, const std::string& origin) {
  Location loc{origin, 0, 0};
  if (mark.line >= 0) {
    loc.line = mark.line + 1;
    loc.column = mark.column + 1;
  }
  return loc;
}

// Counts the values converted: an alias is converted (copied) at every use, so a few lines of
// aliases of aliases would otherwise expand to billions of nodes.
struct Budget {
  std::size_t left = max_config_nodes;
};

Node convert(const YAML::Node& y, const std::string& origin, const Location& fallback,
             Budget& budget) {
  Location loc = at(y.Mark(), origin);
  if (budget.left == 0)
    throw ConfigError(loc, "",
                      "more than " + std::to_string(max_config_nodes) +
                          " values (aliases counted at every use): the limit for a config");
  --budget.left;
  if (loc.line == 0) loc = fallback;
  switch (y.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null:
      return Node::null(loc);
    case YAML::NodeType::Scalar: {
      // yaml-cpp tags quoted scalars "!", plain ones "?".
      const bool quoted = y.Tag() == "!";
      return Node::scalar(y.Scalar(), loc, quoted);
    }
    case YAML::NodeType::Sequence: {
      Node n = Node::sequence({}, loc);
      for (const auto& item : y) n.push_back(convert(item, origin, loc, budget));
      return n;
    }
    case YAML::NodeType::Map: {
      Node n = Node::map(loc);
      for (const auto& kv : y) {
        Location kloc = at(kv.first.Mark(), origin);
        if (!kv.first.IsScalar())
          throw ConfigError(kloc, "", "map keys must be scalars (got a complex key)");
        const std::string key = kv.first.Scalar();
        if (const MapEntry* prev = n.find_entry(key))
          throw ConfigError(
              kloc, key,
              "duplicate key '" + key + "' (first given at " + prev->key_location.str() + ")");
        // An empty value ("key:") is marked by yaml-cpp at the next token; use the key instead.
        Node value = convert(kv.second, origin, kloc, budget);
        if (value.is_null()) value.set_location(kloc);
        n.entries().push_back(MapEntry{key, kloc, std::move(value)});
      }
      return n;
    }
  }
  return Node::null(loc);
}

// Key paths inside error messages of nested maps: prefix duplicate-key errors with the parents.
Node parse_document(const std::string& text, const std::string& origin) {
  if (yaml_nesting_depth(text) > max_config_depth)
    throw ConfigError(Location{origin}, "",
                      "nested deeper than " + std::to_string(max_config_depth) +
                          " levels (the limit for a config)");
  YAML::Node y;
  try {
    y = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(at(e.mark, origin), "", "YAML syntax error: " + e.msg);
  } catch (const YAML::Exception& e) {
    throw ConfigError(at(e.mark, origin), "", std::string("YAML error: ") + e.msg);
  }
  Location top{origin, 1, 1};
  Budget budget;
  return convert(y, origin, top, budget);
}

}  // namespace

int yaml_nesting_depth(std::string_view text, int limit) {
  std::vector<std::size_t> indents;  // the block levels open at the current line
  int flow = 0, deepest = 0;
  std::size_t scalar_indent = std::string_view::npos;  // inside a block scalar: its parent's
  std::size_t pos = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    std::size_t i = 0;
    while (i < line.size() && line[i] == ' ') ++i;
    if (i == line.size() || line[i] == '#' || line[i] == '\r') continue;  // blank or comment
    if (scalar_indent != std::string_view::npos) {
      if (i > scalar_indent) continue;  // text of the block scalar
      scalar_indent = std::string_view::npos;
    }
    if (flow == 0) {
      while (!indents.empty() && indents.back() > i) indents.pop_back();
      if (indents.empty() || indents.back() < i) indents.push_back(i);
    }
    int dashes = 0;
    char quote = 0;
    char prev = ' ';
    for (std::size_t j = i; j < line.size(); ++j) {
      const char c = line[j];
      if (quote != 0) {
        if (quote == '"' && c == '\\')
          ++j;
        else if (c == quote)
          quote = 0;
        prev = c;
        continue;
      }
      const bool token_start = prev == ' ' || prev == '\t' || prev == '[' || prev == '{' ||
                               prev == ',' || prev == ':' || j == i;
      if ((c == '"' || c == '\'') && token_start) {
        quote = c;
      } else if (c == '#' && (prev == ' ' || prev == '\t')) {
        break;
      } else if (c == '[' || c == '{') {
        ++flow;
      } else if ((c == ']' || c == '}') && flow > 0) {
        --flow;
      } else if (c == '-' && flow == 0 && (prev == ' ' || j == i) &&
                 (j + 1 == line.size() || line[j + 1] == ' ')) {
        ++dashes;  // a compact nested sequence entry "- - x"
      }
      prev = c;
      const int depth = static_cast<int>(indents.size()) + dashes + flow;
      if (depth > deepest) deepest = depth;
      if (deepest > limit) return limit + 1;
    }
    // "key: |", "- >-": the lines indented deeper that follow are text.
    if (flow == 0 && quote == 0) {
      std::size_t k = line.find_last_not_of(" \t\r");
      while (k != std::string_view::npos && k > i &&
             (line[k] == '-' || line[k] == '+' || (line[k] >= '0' && line[k] <= '9')))
        --k;
      if (k != std::string_view::npos && (line[k] == '|' || line[k] == '>') &&
          (k == i || line[k - 1] == ' '))
        scalar_indent = i;
    }
  }
  return deepest;
}

Node parse(std::string_view yaml, std::string origin) {
  return parse_document(std::string(yaml), origin);
}

Node load_file_raw(const std::filesystem::path& file) {
  const std::string origin = file.string();
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw ConfigError(Location{origin}, "", "cannot read config: it is a directory");
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ConfigError(Location{origin}, "",
                      std::string("cannot open config file: ") + std::strerror(err));
  }
  const auto size = std::filesystem::file_size(file, ec);
  if (!ec && size > max_config_bytes)
    throw ConfigError(Location{origin}, "",
                      "the file has " + std::to_string(size) +
                          " bytes, more than the limit for a "
                          "config (" +
                          std::to_string(max_config_bytes) + " bytes)");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_document(ss.str(), origin);
}

namespace {

// stack: the chain of including files (for cycles); seen: every file merged so far in this load,
// so that a base reached twice (a diamond: two overlays of the same scenario) is merged once, at
// its first appearance, and the second overlay does not reset what the first one changed.
Node load_with_bases(const std::filesystem::path& file, std::vector<std::filesystem::path>& stack,
                     std::vector<std::filesystem::path>& seen) {
  std::error_code ec;
  auto canonical = std::filesystem::weakly_canonical(file, ec);
  if (ec) canonical = std::filesystem::absolute(file);
  Node doc = load_file_raw(file);
  seen.push_back(canonical);
  if (!doc.is_map()) return doc;
  const MapEntry* base = doc.find_entry("base");
  if (!base) return doc;

  std::vector<const Node*> names;
  if (base->value.is_scalar()) {
    names.push_back(&base->value);
  } else if (base->value.is_sequence()) {
    for (const auto& item : base->value.items()) names.push_back(&item);
  } else if (!base->value.is_null()) {
    throw ConfigError(
        base->value.location(), "base",
        "expected a file name or a list of file names, got " + base->value.describe());
  }
  Node merged;
  bool first = true;
  stack.push_back(canonical);
  for (const Node* name : names) {
    if (!name->is_scalar())
      throw ConfigError(name->location(), "base", "expected a file name, got " + name->describe());
    std::filesystem::path p = name->text();
    if (p.is_relative()) p = (file.parent_path() / p).lexically_normal();
    auto pc = std::filesystem::weakly_canonical(p, ec);
    if (ec) pc = std::filesystem::absolute(p);
    if (std::find(stack.begin(), stack.end(), pc) != stack.end()) {
      std::string chain;
      for (const auto& s : stack) chain += s.string() + " -> ";
      throw ConfigError(name->location(), "base", "circular base: " + chain + pc.string());
    }
    if (!std::filesystem::exists(p, ec))
      throw ConfigError(
          name->location(), "base",
          "base config '" + name->text() + "' not found (looked for " + p.string() + ")");
    if (std::find(seen.begin(), seen.end(), pc) != seen.end()) continue;  // merged already
    Node b = load_with_bases(p, stack, seen);
    if (!b.is_map() && !b.is_null())
      throw ConfigError(b.location(), "", "a base config must be a map, got " + b.describe());
    if (first) {
      merged = std::move(b);
      first = false;
    } else {
      merge(merged, b);
    }
  }
  stack.pop_back();
  doc.erase("base");
  if (first) return doc;
  merge(merged, doc);
  return merged;
}

}  // namespace

Node load_file(const std::filesystem::path& file) {
  std::vector<std::filesystem::path> stack, seen;
  return load_with_bases(file, stack, seen);
}

void merge(Node& target, const Node& overlay) {
  if (target.is_map() && overlay.is_map()) {
    for (const auto& e : overlay.entries()) {
      Node* existing = target.find(e.key);
      if (existing && existing->is_map() && e.value.is_map()) {
        merge(*existing, e.value);
      } else {
        target.set(e.key, e.value, e.key_location);
      }
    }
    if (overlay.location().known()) target.set_location(overlay.location());
    return;
  }
  target = overlay;
}

std::vector<PathStep> parse_path(std::string_view path, const Location& where) {
  std::vector<PathStep> steps;
  const std::string full(path);
  auto bad = [&](const std::string& why) -> ConfigError {
    return ConfigError(where, full, "malformed key path: " + why);
  };
  std::size_t i = 0;
  if (path.empty()) throw bad("empty");
  while (i < path.size()) {
    if (path[i] == '[') {
      std::size_t close = path.find(']', i);
      if (close == std::string_view::npos) throw bad("unclosed '['");
      std::string_view digits = path.substr(i + 1, close - i - 1);
      std::int64_t idx = -1;
      if (digits.empty() || !detail::parse_int(digits, idx) || idx < 0 ||
          digits.find_first_not_of("0123456789") != std::string_view::npos)
        throw bad("index '" + std::string(digits) + "' is not a non-negative integer");
      steps.push_back(PathStep{{}, static_cast<std::size_t>(idx)});
      i = close + 1;
      if (i < path.size() && path[i] == '.') {
        ++i;
        if (i == path.size()) throw bad("ends with '.'");
      }
    } else {
      std::size_t end = path.find_first_of(".[", i);
      if (end == std::string_view::npos) end = path.size();
      if (end == i) throw bad("empty key at position " + std::to_string(i + 1));
      steps.push_back(PathStep{std::string(path.substr(i, end - i)), 0});
      i = end;
      if (i < path.size() && path[i] == '.') {
        ++i;
        if (i == path.size()) throw bad("ends with '.'");
      }
    }
  }
  return steps;
}

namespace {
std::string prefix_text(const std::vector<PathStep>& steps, std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i)
    s = steps[i].is_index() ? index_key(s, steps[i].index) : join_key(s, steps[i].key);
  return s;
}
}  // namespace

const Node* find_path(const Node& root, std::string_view path) {
  const Node* n = &root;
  for (const auto& step : parse_path(path)) {
    if (step.is_index()) {
      if (!n->is_sequence() || step.index >= n->items().size()) return nullptr;
      n = &n->items()[step.index];
    } else {
      if (!n->is_map()) return nullptr;
      n = n->find(step.key);
      if (!n) return nullptr;
    }
  }
  return n;
}

void set_path(Node& root, std::string_view path, Node value, const Location& where) {
  const auto steps = parse_path(path, where);
  Node* n = &root;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const auto& step = steps[i];
    const bool last = i + 1 == steps.size();
    const std::string here = prefix_text(steps, i);
    if (step.is_index()) {
      if (n->is_null()) *n = Node::sequence({}, where);
      if (!n->is_sequence())
        throw ConfigError(where, prefix_text(steps, i + 1),
                          "cannot index '" + here + "': it is " + n->describe() + ", not a list");
      if (step.index > n->items().size())
        throw ConfigError(where, prefix_text(steps, i + 1),
                          "index " + std::to_string(step.index) + " is out of range: '" + here +
                              "' has " + std::to_string(n->items().size()) +
                              " items (an index equal to the size appends)");
      if (step.index == n->items().size()) n->push_back(Node::null(where));
      if (last) {
        n->items()[step.index] = std::move(value);
        return;
      }
      n = &n->items()[step.index];
    } else {
      if (n->is_null()) *n = Node::map(where);
      if (!n->is_map())
        throw ConfigError(where, prefix_text(steps, i + 1),
                          "cannot set key '" + step.key + "' in '" + here + "': it is " +
                              n->describe() + ", not a map");
      Node* child = n->find(step.key);
      if (last) {
        n->set(step.key, std::move(value), where);
        return;
      }
      if (!child) child = &n->set(step.key, Node::null(where), where);
      n = child;
    }
  }
  root = std::move(value);  // unreachable: parse_path never returns no steps
}

void apply_override(Node& root, std::string_view assignment) {
  const Location where{"--set " + std::string(assignment), 0, 0};
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw ConfigError(where, "", "expected key.path=value");
  const std::string_view path = assignment.substr(0, eq);
  const std::string text(assignment.substr(eq + 1));
  Node value;
  try {
    value = parse_document(text, where.file);
  } catch (const ConfigError& e) {
    throw ConfigError(where, std::string(path), "cannot parse the value: " + e.message());
  }
  // Locations inside the value only make sense relative to the override itself.
  struct Relocate {
    const Location& where;
    void operator()(Node& n) const {
      n.set_location(where);
      for (auto& item : n.items()) (*this)(item);
      for (auto& e : n.entries()) {
        e.key_location = where;
        (*this)(e.value);
      }
    }
  };
  Relocate{where}(value);
  set_path(root, path, std::move(value), where);
}

void apply_overrides(Node& root, const std::vector<std::string>& assignments) {
  for (const auto& a : assignments) apply_override(root, a);
}

namespace {
void emit(YAML::Emitter& out, const Node& n) {
  switch (n.kind()) {
    case Node::Kind::null:
      out << YAML::Null;
      break;
    case Node::Kind::scalar:
      if (n.quoted())
        out << YAML::DoubleQuoted << n.text();
      else
        out << n.text();
      break;
    case Node::Kind::sequence: {
      bool flow = std::all_of(n.items().begin(), n.items().end(),
                              [](const Node& i) { return i.is_scalar(); });
      if (flow) out << YAML::Flow;
      out << YAML::BeginSeq;
      for (const auto& i : n.items()) emit(out, i);
      out << YAML::EndSeq;
      break;
    }
    case Node::Kind::map:
      out << YAML::BeginMap;
      for (const auto& e : n.entries()) {
        out << YAML::Key << e.key << YAML::Value;
        emit(out, e.value);
      }
      out << YAML::EndMap;
      break;
  }
}
}  // namespace

std::string to_yaml(const Node& node) {
  YAML::Emitter out;
  emit(out, node);
  return std::string(out.c_str()) + "\n";
}

}  // namespace belay::config
