#include "belay/config/schema.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "belay/config/suggest.hpp"
#include "format.hpp"

namespace belay::config {

std::string_view to_string(Type type) {
  switch (type) {
    case Type::boolean:
      return "bool";
    case Type::integer:
      return "int";
    case Type::real:
      return "real";
    case Type::string:
      return "string";
    case Type::enumeration:
      return "enum";
    case Type::real_vector:
      return "real[]";
    case Type::integer_vector:
      return "int[]";
    case Type::string_vector:
      return "string[]";
    case Type::interval:
      return "interval";
    case Type::map:
      return "map";
    case Type::list:
      return "list";
    case Type::any:
      return "any";
  }
  return "?";
}

// ---------------------------------------------------------------------------------------------
// Option

Option Option::boolean(std::string name) {
  return {std::move(name), Type::boolean};
}
Option Option::integer(std::string name) {
  return {std::move(name), Type::integer};
}
Option Option::real(std::string name) {
  return {std::move(name), Type::real};
}
Option Option::string(std::string name) {
  return {std::move(name), Type::string};
}
Option Option::interval(std::string name) {
  return {std::move(name), Type::interval};
}
Option Option::any(std::string name) {
  return {std::move(name), Type::any};
}

Option Option::enumeration(std::string name, std::vector<std::string> allowed) {
  Option o{std::move(name), Type::enumeration};
  o.allowed_ = std::move(allowed);
  return o;
}

Option Option::real_vector(std::string name, std::optional<std::size_t> size) {
  Option o{std::move(name), Type::real_vector};
  o.size_ = size;
  return o;
}

Option Option::integer_vector(std::string name, std::optional<std::size_t> size) {
  Option o{std::move(name), Type::integer_vector};
  o.size_ = size;
  return o;
}

Option Option::string_vector(std::string name, std::optional<std::size_t> size) {
  Option o{std::move(name), Type::string_vector};
  o.size_ = size;
  return o;
}

Option Option::map(std::string name, Schema schema) {
  Option o{std::move(name), Type::map};
  o.nested_ = std::make_shared<const Schema>(std::move(schema));
  return o;
}

Option Option::list(std::string name, Schema schema) {
  Option o{std::move(name), Type::list};
  o.nested_ = std::make_shared<const Schema>(std::move(schema));
  return o;
}

Option& Option::doc(std::string text) {
  doc_ = std::move(text);
  return *this;
}

Option& Option::required(bool value) {
  required_ = value;
  return *this;
}

Option& Option::min(double value) {
  min_ = value;
  return *this;
}

Option& Option::max(double value) {
  max_ = value;
  return *this;
}

Option& Option::size(std::size_t n) {
  size_ = n;
  return *this;
}

Option& Option::default_value(Value value) {
  // Normalise integers given for real options (and integer lists for real lists).
  if (type_ == Type::real) {
    if (auto* p = std::get_if<std::int64_t>(&value)) value = static_cast<double>(*p);
  } else if (type_ == Type::real_vector) {
    if (auto* p = std::get_if<std::vector<std::int64_t>>(&value))
      value = std::vector<double>(p->begin(), p->end());
  }
  default_ = std::move(value);
  return *this;
}

namespace {

bool numeric(Type t) {
  return t == Type::integer || t == Type::real || t == Type::real_vector ||
         t == Type::integer_vector || t == Type::interval;
}

std::string bounds_text(std::optional<double> lo, std::optional<double> hi) {
  if (lo && hi)
    return " in [" + detail::format_number(*lo) + ", " + detail::format_number(*hi) + "]";
  if (lo) return " >= " + detail::format_number(*lo);
  if (hi) return " <= " + detail::format_number(*hi);
  return "";
}

}  // namespace

std::string Option::expected() const {
  const std::string b = bounds_text(min_, max_);
  const std::string count = size_ ? std::to_string(*size_) + " " : std::string();
  switch (type_) {
    case Type::boolean:
      return "a boolean (true or false)";
    case Type::integer:
      return "an integer" + b;
    case Type::real:
      return "a number" + b;
    case Type::string:
      return "a string";
    case Type::enumeration:
      return "one of " + detail::join(allowed_, "'");
    case Type::real_vector:
      return "a list of " + count + "numbers" + (b.empty() ? "" : " each" + b);
    case Type::integer_vector:
      return "a list of " + count + "integers" + (b.empty() ? "" : " each" + b);
    case Type::string_vector:
      return "a list of " + count + "strings";
    case Type::interval:
      return "an interval [lower, upper] with lower <= upper" + (b.empty() ? "" : ", both" + b);
    case Type::map:
      return "a map";
    case Type::list:
      return "a list of maps";
    case Type::any:
      return "anything";
  }
  return "?";
}

void Option::check() const {
  auto bad = [&](const std::string& what) {
    throw std::invalid_argument("config option '" + name_ + "': " + what);
  };
  if (name_.empty()) bad("empty option name");
  if ((min_ || max_) && !numeric(type_)) bad("bounds on a non-numeric option");
  if (min_ && max_ && *min_ > *max_)
    bad("min " + detail::format_number(*min_) + " > max " + detail::format_number(*max_));
  if (size_ && type_ != Type::real_vector && type_ != Type::integer_vector &&
      type_ != Type::string_vector)
    bad("a size on a non-vector option");
  if (type_ == Type::enumeration && allowed_.empty()) bad("an enumeration without allowed values");
  if (required_ && default_) bad("both required and a default value");
  if (default_) {
    // A default must itself be valid: validate its document form.
    Schema probe;
    Option copy = *this;
    copy.default_.reset();
    copy.required_ = true;
    probe.add(copy);
    Node doc = Node::map();
    doc.set(name_, to_node(*default_));
    try {
      (void)validate(doc, probe);
    } catch (const ConfigError& e) {
      bad("invalid default: " + e.message());
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Schema

Schema::Schema(std::initializer_list<Option> options) {
  for (const auto& o : options) add(o);
}

Schema& Schema::add(Option option) {
  if (find(option.name()))
    throw std::invalid_argument("config schema: duplicate option '" + option.name() + "'");
  option.check();
  options_.push_back(std::move(option));
  return *this;
}

const Option* Schema::find(std::string_view name) const {
  for (const auto& o : options_)
    if (o.name() == name) return &o;
  return nullptr;
}

std::vector<std::string> Schema::names() const {
  std::vector<std::string> out;
  for (const auto& o : options_) out.push_back(o.name());
  return out;
}

namespace {
std::string value_text(const Value& v);

std::string value_text(const Value& v) {
  struct V {
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(std::int64_t i) const { return std::to_string(i); }
    std::string operator()(double d) const { return detail::format_number(d); }
    std::string operator()(const std::string& s) const { return "\"" + s + "\""; }
    std::string operator()(const std::vector<double>& v) const {
      std::vector<std::string> s;
      for (double x : v) s.push_back(detail::format_number(x));
      return "[" + detail::join(s) + "]";
    }
    std::string operator()(const std::vector<std::int64_t>& v) const {
      std::vector<std::string> s;
      for (auto x : v) s.push_back(std::to_string(x));
      return "[" + detail::join(s) + "]";
    }
    std::string operator()(const std::vector<std::string>& v) const {
      return "[" + detail::join(v, "\"") + "]";
    }
    std::string operator()(const Interval& i) const {
      return "[" + detail::format_number(i.lower) + ", " + detail::format_number(i.upper) + "]";
    }
    std::string operator()(const Options&) const { return "{...}"; }
    std::string operator()(const std::vector<Options>& v) const {
      return "[" + std::to_string(v.size()) + " maps]";
    }
    std::string operator()(const Node&) const { return "<node>"; }
  };
  return std::visit(V{}, v);
}
}  // namespace

std::string Schema::describe(int indent) const {
  std::string out;
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  for (const auto& o : options_) {
    out += pad + o.name() + " (" + std::string(to_string(o.type()));
    if (o.fixed_size()) out += ", size " + std::to_string(*o.fixed_size());
    out += o.is_required() ? ", required" : "";
    if (o.default_value()) out += ", default " + value_text(*o.default_value());
    out += ")";
    if (!o.doc().empty()) out += ": " + o.doc();
    out += "\n" + pad + "    expects " + o.expected() + "\n";
    if (o.schema()) out += o.schema()->describe(indent + 4);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Validation

namespace {

class Validator {
 public:
  std::vector<Issue> issues;

  void issue(const Location& loc, std::string key, std::string message) {
    issues.push_back(Issue{loc, std::move(key), std::move(message)});
  }

  Options map(const Node& node, const Schema& schema, const std::string& path,
              const Location& fallback) {
    Location where = node.location().known() ? node.location() : fallback;
    Options out(path, where);
    if (!node.is_null() && !node.is_map()) {
      std::string msg = "expected a map";
      if (!schema.empty()) msg += " with keys " + detail::join(schema.names());
      issue(where, path, msg + ", got " + node.describe());
      return out;
    }
    // Unknown and duplicate keys.
    const auto known = schema.names();
    for (std::size_t i = 0; i < node.entries().size(); ++i) {
      const MapEntry& e = node.entries()[i];
      const Location& kloc = e.key_location.known() ? e.key_location : where;
      for (std::size_t j = 0; j < i; ++j) {
        if (node.entries()[j].key == e.key) {
          issue(kloc, join_key(path, e.key),
                "duplicate key (first given at " + node.entries()[j].key_location.str() + ")");
          break;
        }
      }
      if (!schema.find(e.key)) {
        std::string msg = "unknown key '" + e.key + "'";
        msg += did_you_mean(e.key, known);
        msg += known.empty() ? std::string(" (no keys are allowed here)")
                             : " (expected one of: " + detail::join(known) + ")";
        issue(kloc, join_key(path, e.key), msg);
      }
    }
    for (const Option& opt : schema.options()) {
      const std::string key = join_key(path, opt.name());
      const MapEntry* e = node.find_entry(opt.name());
      if (!e || e->value.is_null()) {
        Location at =
            e ? (e->value.location().known() ? e->value.location() : e->key_location) : where;
        if (opt.is_required()) {
          std::string msg = "missing required key '" + opt.name() + "' (expected " + opt.expected();
          if (!opt.doc().empty()) msg += ": " + opt.doc();
          issue(at, key, msg + ")");
        } else if (opt.default_value()) {
          out.set(opt.name(), *opt.default_value(), at, true);
        } else if (opt.type() == Type::map) {
          out.set(opt.name(), map(Node::null(at), *opt.schema(), key, at), at, true);
        } else if (opt.type() == Type::list) {
          out.set(opt.name(), std::vector<Options>{}, at, true);
        }
        continue;
      }
      if (auto v = value(e->value, opt, key))
        out.set(opt.name(), std::move(*v), e->value.location());
    }
    return out;
  }

 private:
  bool check_bounds(double v, const Option& opt, const Location& loc, const std::string& key) {
    bool ok = !(opt.min_value() && !(v >= *opt.min_value())) &&
              !(opt.max_value() && !(v <= *opt.max_value()));
    if (!ok) {
      std::string b = bounds_text(opt.min_value(), opt.max_value());
      const bool integral = opt.type() == Type::integer || opt.type() == Type::integer_vector;
      issue(loc, key,
            "value " + detail::format_number(v) + " is out of bounds: expected " +
                (integral ? "an integer" : "a number") + b);
    }
    return ok;
  }

  std::optional<double> real(const Node& n, const Option& opt, const std::string& key) {
    double d = 0;
    bool parsed = false;
    if (n.is_scalar() && !n.quoted()) {
      std::int64_t i = 0;
      if (detail::parse_int(n.text(), i)) {
        d = static_cast<double>(i);
        parsed = true;
      } else {
        parsed = detail::parse_real(n.text(), d);
      }
    }
    if (!parsed) {
      issue(n.location(), key, "expected a number, got " + n.describe());
      return std::nullopt;
    }
    if (!check_bounds(d, opt, n.location(), key)) return std::nullopt;
    return d;
  }

  std::optional<std::int64_t> integer(const Node& n, const Option& opt, const std::string& key) {
    std::int64_t i = 0;
    if (n.is_scalar() && !n.quoted() && detail::parse_int(n.text(), i)) {
      if (!check_bounds(static_cast<double>(i), opt, n.location(), key)) return std::nullopt;
      return i;
    }
    issue(n.location(), key, "expected an integer, got " + n.describe());
    return std::nullopt;
  }

  std::optional<std::string> string(const Node& n, const std::string& key) {
    if (n.is_scalar()) return n.text();
    issue(n.location(), key, "expected a string, got " + n.describe());
    return std::nullopt;
  }

  bool sized_sequence(const Node& n, const Option& opt, const std::string& key,
                      std::string_view what) {
    const std::string count =
        opt.fixed_size() ? std::to_string(*opt.fixed_size()) + " " : std::string();
    if (!n.is_sequence()) {
      issue(n.location(), key,
            "expected a list of " + count + std::string(what) + ", got " + n.describe());
      return false;
    }
    if (opt.fixed_size() && n.items().size() != *opt.fixed_size()) {
      issue(n.location(), key,
            "wrong size: expected a list of " + count + std::string(what) + ", got " +
                std::to_string(n.items().size()) + (n.items().size() == 1 ? " item" : " items"));
      return false;
    }
    return true;
  }

  std::optional<Value> value(const Node& n, const Option& opt, const std::string& key) {
    switch (opt.type()) {
      case Type::boolean: {
        bool b = false;
        if (n.is_scalar() && !n.quoted() && detail::parse_bool(n.text(), b)) return Value(b);
        issue(n.location(), key, "expected a boolean (true or false), got " + n.describe());
        return std::nullopt;
      }
      case Type::integer:
        if (auto i = integer(n, opt, key)) return Value(*i);
        return std::nullopt;
      case Type::real:
        if (auto d = real(n, opt, key)) return Value(*d);
        return std::nullopt;
      case Type::string:
        if (auto s = string(n, key)) return Value(std::move(*s));
        return std::nullopt;
      case Type::enumeration: {
        if (n.is_scalar()) {
          for (const auto& a : opt.allowed())
            if (a == n.text()) return Value(a);
          std::string msg =
              "expected one of " + detail::join(opt.allowed(), "'") + ", got '" + n.text() + "'";
          msg += did_you_mean(n.text(), opt.allowed());
          issue(n.location(), key, msg);
        } else {
          issue(n.location(), key, "expected " + opt.expected() + ", got " + n.describe());
        }
        return std::nullopt;
      }
      case Type::real_vector: {
        if (!sized_sequence(n, opt, key, "numbers")) return std::nullopt;
        std::vector<double> out;
        bool ok = true;
        for (std::size_t i = 0; i < n.items().size(); ++i) {
          auto d = real(n.items()[i], opt, index_key(key, i));
          ok = ok && d.has_value();
          if (d) out.push_back(*d);
        }
        if (!ok) return std::nullopt;
        return Value(std::move(out));
      }
      case Type::integer_vector: {
        if (!sized_sequence(n, opt, key, "integers")) return std::nullopt;
        std::vector<std::int64_t> out;
        bool ok = true;
        for (std::size_t i = 0; i < n.items().size(); ++i) {
          auto v = integer(n.items()[i], opt, index_key(key, i));
          ok = ok && v.has_value();
          if (v) out.push_back(*v);
        }
        if (!ok) return std::nullopt;
        return Value(std::move(out));
      }
      case Type::string_vector: {
        if (!sized_sequence(n, opt, key, "strings")) return std::nullopt;
        std::vector<std::string> out;
        bool ok = true;
        for (std::size_t i = 0; i < n.items().size(); ++i) {
          auto v = string(n.items()[i], index_key(key, i));
          ok = ok && v.has_value();
          if (v) out.push_back(*v);
        }
        if (!ok) return std::nullopt;
        return Value(std::move(out));
      }
      case Type::interval:
        return interval(n, opt, key);
      case Type::map:
        return Value(map(n, *opt.schema(), key, n.location()));
      case Type::list: {
        if (!n.is_sequence()) {
          issue(n.location(), key, "expected a list of maps, got " + n.describe());
          return std::nullopt;
        }
        std::vector<Options> out;
        for (std::size_t i = 0; i < n.items().size(); ++i)
          out.push_back(map(n.items()[i], *opt.schema(), index_key(key, i), n.location()));
        return Value(std::move(out));
      }
      case Type::any:
        return Value(n);
    }
    return std::nullopt;
  }

  std::optional<Value> interval(const Node& n, const Option& opt, const std::string& key) {
    const Node* lo = nullptr;
    const Node* hi = nullptr;
    std::string lo_key, hi_key;
    if (n.is_sequence() && n.items().size() == 2) {
      lo = &n.items()[0];
      hi = &n.items()[1];
      lo_key = index_key(key, 0);
      hi_key = index_key(key, 1);
    } else if (n.is_map()) {
      lo = n.find("min");
      hi = n.find("max");
      for (const auto& e : n.entries())
        if (e.key != "min" && e.key != "max")
          issue(e.key_location, join_key(key, e.key),
                "unknown key '" + e.key + "' in an interval (expected min, max)");
      if (!lo || !hi) {
        issue(n.location(), key,
              std::string("missing '") + (lo ? "max" : "min") +
                  "' in an interval {min: lower, max: upper}");
        return std::nullopt;
      }
      lo_key = join_key(key, "min");
      hi_key = join_key(key, "max");
    } else {
      issue(n.location(), key,
            "expected an interval [lower, upper] or {min: lower, max: upper}, got " + n.describe());
      return std::nullopt;
    }
    auto l = real(*lo, opt, lo_key);
    auto h = real(*hi, opt, hi_key);
    if (!l || !h) return std::nullopt;
    if (*l > *h) {
      issue(n.location(), key,
            "empty interval: lower bound " + detail::format_number(*l) + " > upper bound " +
                detail::format_number(*h));
      return std::nullopt;
    }
    return Value(Interval{*l, *h});
  }
};

}  // namespace

Options validate(const Node& node, const Schema& schema, std::string_view path) {
  Validator v;
  Options out = v.map(node, schema, std::string(path), node.location());
  if (!v.issues.empty()) {
    // Report in document order (file, line, column); issues without a line keep their place last.
    std::stable_sort(v.issues.begin(), v.issues.end(), [](const Issue& a, const Issue& b) {
      if (a.location.file != b.location.file) return false;
      const int la = a.location.line > 0 ? a.location.line : INT_MAX;
      const int lb = b.location.line > 0 ? b.location.line : INT_MAX;
      return std::tie(la, a.location.column) < std::tie(lb, b.location.column);
    });
    throw ConfigError(std::move(v.issues));
  }
  return out;
}

Options validate(const Options& options, const Schema& schema) {
  return validate(options.to_node(), schema, options.path());
}

}  // namespace belay::config
