#include "options.hpp"

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpRegOptions.hpp>

#include <algorithm>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <sstream>

#include "belay/config/suggest.hpp"
#include "belay/ipopt/solver.hpp"
#include "journal.hpp"

namespace belay::ipopt {

std::string version() {
  return IPOPT_VERSION;
}

namespace detail {

namespace {

// Ipopt's registered options, built once. Ipopt's reference counts are not atomic: every use
// holds the mutex.
struct Registry {
  std::mutex mutex;
  Ipopt::SmartPtr<Ipopt::RegisteredOptions> options;
  Ipopt::SmartPtr<Ipopt::Journalist> journalist;
  Ipopt::SmartPtr<Ipopt::OptionsList> scratch;
  std::string errors;

  Registry() {
    options = new Ipopt::RegisteredOptions();
    Ipopt::IpoptApplication::RegisterAllIpoptOptions(options);
    journalist = new Ipopt::Journalist();
    Ipopt::SmartPtr<Ipopt::Journal> j = new FunctionJournal(
        "belay_errors", Ipopt::J_ERROR, [this](std::string_view s) { errors.append(s); });
    journalist->AddJournal(j);
  }
};

Registry& registry() {
  static Registry r;
  return r;
}

// "; did you mean 'x' or 'y'?" for the registered names closest to `name`, or "".
std::string suggestions(Registry& r, const std::string& name) {
  std::vector<std::string> names;
  for (const auto& [other, opt] : r.options->RegisteredOptionsList()) names.push_back(other);
  return config::did_you_mean(name, names, 3);
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && (s[b] == '\n' || s[b] == ' ')) ++b;
  return s.substr(b);
}

const char* type_name(const nlp::OptionValue& v) {
  switch (v.index()) {
    case 0:
      return "a boolean";
    case 1:
      return "an integer";
    case 2:
      return "a real number";
    default:
      return "a string";
  }
}

bool parse_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

bool parse_long(const std::string& s, long& out) {
  const char* b = s.data();
  const char* e = b + s.size();
  if (b != e && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, e, out);
  return ec == std::errc() && p == e && b != e;
}

std::string valid_strings(const Ipopt::RegisteredOption& opt) {
  std::string s;
  for (const auto& e : opt.GetValidStrings()) s += (s.empty() ? "'" : ", '") + e.value_ + "'";
  return s;
}

[[noreturn]] void wrong_type(const std::string& name, const nlp::OptionValue& value,
                             const std::string& expected) {
  throw OptionError(name, "Ipopt option '" + name + "' expects " + expected + ", got " +
                              type_name(value) + " (" + to_string(value) + ")");
}

}  // namespace

std::string to_string(const nlp::OptionValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) {
          return v ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::string>) {
          return "'" + v + "'";
        } else {
          std::ostringstream s;
          s.precision(17);
          s << v;
          return s.str();
        }
      },
      value);
}

nlp::OptionValue convert(const std::string& name, const nlp::OptionValue& value) {
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  Ipopt::SmartPtr<const Ipopt::RegisteredOption> opt = r.options->GetOption(name);
  if (Ipopt::IsNull(opt)) {
    // Ipopt's own words, then belay's suggestions.
    Ipopt::OptionsList list(r.options, r.journalist);
    r.errors.clear();
    list.SetStringValue(name, "x");
    const std::string ipopt_says = trim(r.errors);
    throw OptionError(name, "unknown Ipopt option '" + name + "'" + suggestions(r, name) +
                                (ipopt_says.empty() ? "" : " (Ipopt: " + ipopt_says + ")"));
  }
  switch (opt->Type()) {
    case Ipopt::OT_Number: {
      if (const auto* d = std::get_if<double>(&value)) return *d;
      if (const auto* l = std::get_if<long>(&value)) return static_cast<double>(*l);
      double d = 0;
      if (const auto* s = std::get_if<std::string>(&value); s && parse_double(*s, d)) return d;
      wrong_type(name, value, "a real number");
    }
    case Ipopt::OT_Integer: {
      long l = 0;
      if (const auto* p = std::get_if<long>(&value)) {
        l = *p;
      } else if (const auto* d = std::get_if<double>(&value);
                 d && std::isfinite(*d) && std::floor(*d) == *d && std::abs(*d) < 1e18) {
        l = static_cast<long>(*d);
      } else if (const auto* s = std::get_if<std::string>(&value); !(s && parse_long(*s, l))) {
        wrong_type(name, value, "an integer");
      }
      if (l < INT_MIN || l > INT_MAX)
        throw OptionError(name, "Ipopt option '" + name + "': " + std::to_string(l) +
                                    " does not fit Ipopt's integer type");
      return l;
    }
    case Ipopt::OT_String: {
      if (const auto* s = std::get_if<std::string>(&value)) return *s;
      if (const auto* b = std::get_if<bool>(&value)) {
        const auto valid = opt->GetValidStrings();
        const bool yes_no = std::any_of(valid.begin(), valid.end(),
                                        [](const auto& e) { return e.value_ == "yes"; });
        if (yes_no) return std::string(*b ? "yes" : "no");
      }
      wrong_type(name, value, "a string (" + valid_strings(*opt) + ")");
    }
    default:
      throw OptionError(name, "Ipopt option '" + name + "' has an unknown type");
  }
}

void set(Ipopt::OptionsList& options, const std::string& name, const nlp::OptionValue& value,
         std::string& errors) {
  errors.clear();
  bool ok = false;
  if (const auto* d = std::get_if<double>(&value))
    ok = options.SetNumericValue(name, *d);
  else if (const auto* l = std::get_if<long>(&value))
    ok = options.SetIntegerValue(name, static_cast<Ipopt::Index>(*l));
  else if (const auto* s = std::get_if<std::string>(&value))
    ok = options.SetStringValue(name, *s);
  if (!ok) {
    const std::string ipopt_says = trim(errors);
    throw OptionError(name, "Ipopt refused option '" + name + "' = " + to_string(value) +
                                (ipopt_says.empty() ? "" : ": " + ipopt_says));
  }
}

nlp::OptionValue check(const std::string& name, const nlp::OptionValue& value) {
  nlp::OptionValue converted = convert(name, value);
  Registry& r = registry();
  std::lock_guard lock(r.mutex);
  Ipopt::OptionsList list(r.options, r.journalist);
  set(list, name, converted, r.errors);
  return converted;
}

}  // namespace detail

std::vector<OptionInfo> registered_options() {
  auto& r = detail::registry();
  std::lock_guard lock(r.mutex);
  std::vector<OptionInfo> out;
  const double inf = std::numeric_limits<double>::infinity();
  for (const auto& [name, opt] : r.options->RegisteredOptionsList()) {
    OptionInfo info;
    info.name = name;
    info.description = opt->ShortDescription();
    info.category = opt->RegisteringCategory();
    switch (opt->Type()) {
      case Ipopt::OT_Number:
        info.type = OptionInfo::Type::real;
        info.lower = opt->HasLower() ? opt->LowerNumber() : -inf;
        info.upper = opt->HasUpper() ? opt->UpperNumber() : inf;
        info.lower_strict = opt->HasLower() && opt->LowerStrict();
        info.upper_strict = opt->HasUpper() && opt->UpperStrict();
        info.default_value = opt->DefaultNumber();
        break;
      case Ipopt::OT_Integer:
        info.type = OptionInfo::Type::integer;
        info.lower = opt->HasLower() ? opt->LowerInteger() : -inf;
        info.upper = opt->HasUpper() ? opt->UpperInteger() : inf;
        info.default_value = static_cast<long>(opt->DefaultInteger());
        break;
      default:
        info.type = OptionInfo::Type::string;
        for (const auto& e : opt->GetValidStrings()) info.valid.push_back(e.value_);
        info.default_value = opt->DefaultString();
        break;
    }
    out.push_back(std::move(info));
  }
  return out;
}

namespace {

// An option value as Ipopt prints it (no quotes), for the schema's docs.
std::string default_text(const nlp::OptionValue& v) {
  std::ostringstream s;
  std::visit([&s](const auto& x) { s << x; }, v);
  return s.str();
}

}  // namespace

config::Schema IpoptSolver::schema() {
  config::Schema schema;
  for (const OptionInfo& o : registered_options()) {
    std::string doc = o.description;
    if (!o.category.empty()) doc += " [" + o.category + "]";
    doc += " (Ipopt default: " + default_text(o.default_value) + ")";
    switch (o.type) {
      case OptionInfo::Type::real: {
        auto opt = config::Option::real(o.name).doc(doc);
        if (std::isfinite(o.lower)) opt.min(o.lower);
        if (std::isfinite(o.upper)) opt.max(o.upper);
        schema.add(std::move(opt));
        break;
      }
      case OptionInfo::Type::integer: {
        auto opt = config::Option::integer(o.name).doc(doc);
        if (std::isfinite(o.lower)) opt.min(o.lower);
        if (std::isfinite(o.upper)) opt.max(o.upper);
        schema.add(std::move(opt));
        break;
      }
      case OptionInfo::Type::string:
        if (o.valid.size() == 1 && o.valid[0] == "*")
          schema.add(config::Option::string(o.name).doc(doc));
        else
          schema.add(config::Option::enumeration(o.name, o.valid).doc(doc));
        break;
    }
  }
  return schema;
}

}  // namespace belay::ipopt
