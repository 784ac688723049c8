#include <map>

#include "belay/ocp/model.hpp"
#include "belay/sym/function.hpp"
#include "belay/sym/parse.hpp"
#include "common.hpp"

namespace belay::terms {

config::Schema Expression::schema() {
  using config::Option;
  config::Schema s;
  s.add(ocp::placement_option("all"));
  s.add(Option::string("cost").doc(
      "A cost formula over states, controls, parameters, dt and model quantities"));
  s.add(Option::string("constraint")
            .doc("A constraint formula: lower <= formula <= upper, or a comparison such as 'x1 >= "
                 "-0.25'"));
  s.add(Option::real("weight").default_value(1.0).doc("Weight of the cost"));
  s.add(Option::boolean("running").default_value(false).doc(
      "The cost is a running cost, integrated over the interval by the transcription (needs "
      "controls)"));
  s.add(Option::real("lower").doc("Lower bound of the constraint (default -inf)"));
  s.add(Option::real("upper").doc("Upper bound of the constraint (default +inf)"));
  s.add(Option::real("equals").doc("Value of an equality constraint"));
  s.add(ocp::family_option("expression"));
  return s;
}

namespace {
bool is_comparison(sym::Op op) {
  return op == sym::Op::Lt || op == sym::Op::Le || op == sym::Op::Eq || op == sym::Op::Ne;
}
}  // namespace

Expression::Expression(const config::Options& options) : TermBase("expression", options) {
  const bool cost = options.has("cost"), constraint = options.has("constraint");
  if (cost == constraint)
    options.fail(cost ? "constraint" : "cost", cost ? "give either 'cost' or 'constraint', not both"
                                                    : "needs a 'cost' or a 'constraint' formula");
  is_cost_ = cost;
  key_ = cost ? "cost" : "constraint";
  formula_ = options.get<std::string>(key_);
  weight_ = options.get<double>("weight");
  running_ = options.get<bool>("running");
  for (const char* k : {"lower", "upper", "equals"})
    if (is_cost_ && options.has(k)) options.fail(k, "only for a 'constraint'");
  if (!is_cost_) {
    if (!options.is_default("weight")) options.fail("weight", "only for a 'cost'");
    if (running_) options.fail("running", "only for a 'cost'");
  }
  // Parse once over placeholder symbols, one per name (substituted by the stage's in build()).
  auto record = [this](std::string_view name) -> std::optional<sym::Expr> {
    if (name == "pi" || name == "e") return std::nullopt;
    for (std::size_t i = 0; i < names_.size(); ++i)
      if (names_[i] == name) return placeholders_[i];
    names_.emplace_back(name);
    placeholders_.push_back(sym::Expr::symbol(std::string(name)));
    return placeholders_.back();
  };
  try {
    g_ = sym::parse(formula_, record);
  } catch (const sym::ParseError& e) {
    options.fail(key_, "cannot parse '" + formula_ + "': " + e.reason() + " at column " +
                           std::to_string(e.column()));
  }
  for (const auto& n : names_)
    if (n == "dt") needs_controls_ = true;
  if (running_) needs_controls_ = true;
  if (is_cost_) return;
  // Constraint bounds.
  const bool lo = options.has("lower"), hi = options.has("upper"), eq = options.has("equals");
  if (eq && (lo || hi)) options.fail("equals", "give either 'equals' or 'lower'/'upper', not both");
  if (eq) {
    lower_ = upper_ = options.get<double>("equals");
  } else if (lo || hi) {
    lower_ = lo ? options.get<double>("lower") : -ocp::inf;
    upper_ = hi ? options.get<double>("upper") : ocp::inf;
    if (lower_ > upper_) options.fail("lower", "lower bound > upper bound");
  } else if (is_comparison(g_.op())) {
    if (g_.op() == sym::Op::Ne)
      options.fail(key_, "'!=' cannot be a constraint; use <, <=, >, >= or ==");
    const sym::Expr a = g_.dep(0), b = g_.dep(1);
    const bool equality = g_.op() == sym::Op::Eq;
    // a <= b (or a == b).
    if (b.is_constant() && !a.is_constant()) {
      g_ = a;
      upper_ = b.value();
      lower_ = equality ? upper_ : -ocp::inf;
    } else if (a.is_constant() && !b.is_constant()) {
      g_ = b;
      lower_ = a.value();
      upper_ = equality ? lower_ : ocp::inf;
    } else {
      g_ = a - b;
      upper_ = 0;
      lower_ = equality ? 0 : -ocp::inf;
    }
  } else {
    options.fail(
        key_,
        "a constraint needs 'lower', 'upper' or 'equals', or a comparison in the formula such as "
        "'x1 >= -0.25'");
  }
}

ocp::TermOutput Expression::build(const ocp::Stage& stage) const {
  ocp::TermOutput out;
  const auto sets = ocp::VariableSets::of(stage);
  const std::vector<std::string> quantities =
      stage.model ? stage.model->quantities() : std::vector<std::string>{};
  std::map<std::string, sym::VectorX> quantity_values;
  auto known = [&] {
    std::string k = ocp::known_variables(sets);
    for (const auto& q : quantities) k += ", " + q;
    return k;
  };
  std::vector<sym::Expr> to(names_.size());
  bool all_available = true;
  // Resolves one name; nullopt if unknown.
  auto resolve = [&](const std::string& name) -> std::optional<sym::Expr> {
    if (auto found = ocp::find_variable(name, sets)) {
      if (found->size() != 1)
        options_.fail(key_, "'" + name + "' is a vector (" + found->front().name + " .. " +
                                found->back().name + "); use its components in '" + formula_ + "'");
      if (!ocp::available(stage, found->front())) {
        all_available = false;
        return sym::Expr(0.0);
      }
      return ocp::stage_value(stage, found->front());
    }
    for (const auto& q : quantities) {
      int index = -1;
      if (name == q) {
        index = 0;
      } else if (name.size() > q.size() + 2 && name.compare(0, q.size() + 1, q + "[") == 0 &&
                 name.back() == ']') {
        try {
          index = std::stoi(name.substr(q.size() + 1, name.size() - q.size() - 2));
        } catch (const std::exception&) {
          continue;
        }
      } else {
        continue;
      }
      auto it = quantity_values.find(q);
      if (it == quantity_values.end())
        it = quantity_values.emplace(q, stage.model->quantity(q, stage.x, stage.u)).first;
      const sym::VectorX& v = it->second;
      if (name == q && v.size() != 1)
        options_.fail(key_, "quantity '" + q + "' has " + std::to_string(v.size()) +
                                " components; write " + q + "[0] .. " + q + "[" +
                                std::to_string(v.size() - 1) + "]");
      if (index < 0 || index >= v.size())
        options_.fail(key_, "quantity '" + q + "' has " + std::to_string(v.size()) +
                                " components, not index " + std::to_string(index));
      return v[index];
    }
    return std::nullopt;
  };
  for (std::size_t i = 0; i < names_.size(); ++i) {
    auto e = resolve(names_[i]);
    if (!e) {
      // Locate the name in the formula (the first use) through the parser.
      int column = 0;
      try {
        (void)sym::parse(formula_, [&](std::string_view n) -> std::optional<sym::Expr> {
          if (n == names_[i]) return std::nullopt;
          return sym::Expr(0.0);
        });
      } catch (const sym::ParseError& err) {
        column = err.column();
      }
      options_.fail(key_,
                    "unknown variable '" + names_[i] + "'" +
                        (column > 0 ? " at column " + std::to_string(column) : std::string()) +
                        " of '" + formula_ + "'; known: " + known());
    }
    to[i] = *e;
  }
  if (!all_available) return out;  // a control at the final node: not applied there
  if (needs_controls_ && !stage.has_controls()) return out;
  const sym::Expr value = sym::substitute({g_}, placeholders_, to).front();
  if (is_cost_) {
    const sym::Expr c = weight_ * value;
    if (running_) {
      out.has_running_cost = true;
      out.running_cost = c;
    } else {
      out.has_cost = true;
      out.cost = c;
    }
    return out;
  }
  out.rows.g.resize(1);
  out.rows.g[0] = value;
  out.rows.lower = {lower_};
  out.rows.upper = {upper_};
  return out;
}

}  // namespace belay::terms
