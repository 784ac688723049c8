// The options of the NLopt backend: their table, and checking a value against it.
#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "belay/nlopt/solver.hpp"

namespace belay::nlopt {

ProblemTooLarge::~ProblemTooLarge() = default;

std::string version() {
  int major = 0, minor = 0, bugfix = 0;
  nlopt_version(&major, &minor, &bugfix);
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(bugfix);
}

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

OptionInfo real(std::string name, double def, double lower, double upper, std::string doc) {
  return {std::move(name), OptionInfo::Type::real, std::move(doc), lower, upper, {}, def};
}
OptionInfo integer(std::string name, long def, double lower, double upper, std::string doc) {
  return {std::move(name), OptionInfo::Type::integer, std::move(doc), lower, upper, {}, def};
}
OptionInfo choice(std::string name, std::vector<std::string> valid, std::string doc) {
  std::string def = valid.front();
  return {std::move(name), OptionInfo::Type::choice, std::move(doc), 0, 0, std::move(valid), def};
}

std::string text(const nlp::OptionValue& v) {
  std::ostringstream s;
  s.precision(17);
  std::visit(
      [&s](const auto& x) {
        if constexpr (std::is_same_v<std::decay_t<decltype(x)>, std::string>)
          s << "'" << x << "'";
        else if constexpr (std::is_same_v<std::decay_t<decltype(x)>, bool>)
          s << (x ? "true" : "false");
        else
          s << x;
      },
      v);
  return s.str();
}

}  // namespace

const std::vector<OptionInfo>& option_infos() {
  // Defaults: tight enough that SLSQP agrees with Ipopt at tol 1e-8 on the benchmark problems;
  // the size limits keep SLSQP's dense work space below about 200 MB.
  static const std::vector<OptionInfo> infos{
      choice("algorithm", {"slsqp", "auglag"},
             "slsqp: LD_SLSQP (constraints directly); auglag: AUGLAG, every constraint in the "
             "augmented Lagrangian, subproblems solved by `local`"),
      choice("local", {"lbfgs", "slsqp"}, "auglag: the bound-constrained subproblem solver"),
      real("ftol_rel", 1e-10, 0, inf, "Stop when f changes by less than this, relative (0: off)"),
      real("ftol_abs", 0, 0, inf, "Stop when f changes by less than this, absolute (0: off)"),
      real("xtol_rel", 0, 0, inf,
           "Stop when every x_j changes by less than this, relative (0: off)"),
      real("local_ftol_rel", 1e-10, 0, inf, "auglag: ftol_rel of the subproblems (0: off)"),
      real("local_xtol_rel", 0, 0, inf, "auglag: xtol_rel of the subproblems (0: off)"),
      real("constraint_tol", 1e-8, 0, inf,
           "Absolute tolerance of every constraint row (feasibility, and success)"),
      integer("maxeval", 10000, 0, std::numeric_limits<int>::max(),
              "Stop after this many objective evaluations (0: no limit)"),
      real("max_time", 0, 0, inf, "Stop after this wall time [s] (0: no limit)"),
      integer("vector_storage", 0, 0, 1000,
              "auglag with lbfgs: LBFGS's number of stored updates (0: NLopt's heuristic)"),
      integer("max_variables", 2000, 0, std::numeric_limits<int>::max(),
              "Refuse problems with more variables (NLopt's algorithms are dense)"),
      integer("max_dense_entries", 4000000, 0, 1e15,
              "Refuse problems whose dense constraint Jacobian (variables x NLopt rows) is larger"),
      integer("print_level", 0, 0, 1, "1: one line per iteration on stdout"),
  };
  return infos;
}

namespace detail {

const OptionInfo* find_option(const std::string& name) {
  const auto& infos = option_infos();
  auto it =
      std::find_if(infos.begin(), infos.end(), [&](const OptionInfo& o) { return o.name == name; });
  return it == infos.end() ? nullptr : &*it;
}

nlp::OptionValue convert(const std::string& name, const nlp::OptionValue& value) {
  const OptionInfo* o = find_option(name);
  if (o == nullptr) {
    std::string known;
    for (const auto& i : option_infos()) known += (known.empty() ? "" : ", ") + i.name;
    throw OptionError(name, "unknown NLopt option '" + name + "' (options: " + known + ")");
  }
  auto wrong = [&](const std::string& expected) -> OptionError {
    return OptionError(name,
                       "NLopt option '" + name + "' expects " + expected + ", got " + text(value));
  };
  auto range = [&](double v) {
    if (!(v >= o->lower && v <= o->upper)) {
      std::ostringstream s;
      s << "NLopt option '" << name << "' must be in [" << o->lower << ", " << o->upper << "], got "
        << text(value);
      throw OptionError(name, s.str());
    }
  };
  switch (o->type) {
    case OptionInfo::Type::real: {
      double d = 0;
      if (const auto* p = std::get_if<double>(&value))
        d = *p;
      else if (const auto* l = std::get_if<long>(&value))
        d = static_cast<double>(*l);
      else
        throw wrong("a number");
      range(d);
      return d;
    }
    case OptionInfo::Type::integer: {
      long l = 0;
      if (const auto* p = std::get_if<long>(&value))
        l = *p;
      else if (const auto* d = std::get_if<double>(&value);
               d && std::isfinite(*d) && std::floor(*d) == *d && std::abs(*d) < 1e18)
        l = static_cast<long>(*d);
      else
        throw wrong("an integer");
      range(static_cast<double>(l));
      return l;
    }
    case OptionInfo::Type::choice: {
      const auto* s = std::get_if<std::string>(&value);
      if (s == nullptr || std::find(o->valid.begin(), o->valid.end(), *s) == o->valid.end()) {
        std::string valid;
        for (const auto& v : o->valid) valid += (valid.empty() ? "'" : ", '") + v + "'";
        throw wrong("one of " + valid);
      }
      return *s;
    }
  }
  throw wrong("a known type");
}

}  // namespace detail

NloptSolver::NloptSolver() {
  for (const auto& o : option_infos()) options_[o.name] = o.default_value;
}

NloptSolver::NloptSolver(const nlp::OptionMap& options) : NloptSolver() {
  for (const auto& [name, value] : options) set_option(name, value);
}

void NloptSolver::set_option(const std::string& name, const nlp::OptionValue& value) {
  options_[name] = detail::convert(name, value);
}

config::Schema NloptSolver::schema() {
  config::Schema schema;
  for (const OptionInfo& o : option_infos()) {
    switch (o.type) {
      case OptionInfo::Type::real: {
        auto opt = config::Option::real(o.name)
                       .doc(o.description)
                       .default_value(std::get<double>(o.default_value));
        if (std::isfinite(o.lower)) opt.min(o.lower);
        if (std::isfinite(o.upper)) opt.max(o.upper);
        schema.add(std::move(opt));
        break;
      }
      case OptionInfo::Type::integer: {
        auto opt = config::Option::integer(o.name)
                       .doc(o.description)
                       .default_value(std::get<long>(o.default_value));
        if (std::isfinite(o.lower)) opt.min(o.lower);
        if (std::isfinite(o.upper)) opt.max(o.upper);
        schema.add(std::move(opt));
        break;
      }
      case OptionInfo::Type::choice:
        schema.add(config::Option::enumeration(o.name, o.valid)
                       .doc(o.description)
                       .default_value(std::get<std::string>(o.default_value)));
        break;
    }
  }
  return schema;
}

}  // namespace belay::nlopt
