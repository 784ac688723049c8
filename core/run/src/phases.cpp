#include "belay/run/phases.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "belay/config/error.hpp"
#include "belay/config/options.hpp"
#include "belay/config/schema.hpp"
#include "belay/ocp/options.hpp"
#include "belay/sym/parse.hpp"

namespace belay::run {

using config::ConfigError;
using config::Option;
using config::Schema;

int PhasedProblem::find(std::string_view name) const {
  for (std::size_t i = 0; i < phases.size(); ++i)
    if (phases[i].name == name) return static_cast<int>(i);
  return -1;
}

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// The keys of a single-phase problem that a phased one has per phase only.
const char* const per_phase_keys[] = {"model", "horizon", "schedule",      "states",    "controls",
                                      "guess", "terms",   "transcription", "integrator"};

// A ConfigError of a phase's own document, its keys put under the phase's key.
ConfigError under(const ConfigError& e, const std::string& prefix) {
  std::vector<config::Issue> issues;
  for (const auto& i : e.issues())
    issues.push_back(
        {i.location, i.key.empty() ? prefix : config::join_key(prefix, i.key), i.message});
  return ConfigError(std::move(issues));
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "(none)" : s;
}

// Duration bounds of a phase, and its description for errors.
struct Duration {
  double lo = 0, hi = 0;
  std::string text;
};
Duration duration_of(const ocp::Horizon& h) {
  switch (h.mode) {
    case ocp::TimeMode::fixed:
      return {h.T, h.T, "lasts T = " + config::Node::from(h.T).text()};
    case ocp::TimeMode::free:
      return {h.T_min, h.T_max,
              "lasts T in [" + config::Node::from(h.T_min).text() + ", " +
                  config::Node::from(h.T_max).text() + "]"};
    case ocp::TimeMode::per_interval:
      return {h.intervals * h.dt_min, h.intervals * h.dt_max,
              "lasts between " + config::Node::from(h.intervals * h.dt_min).text() + " and " +
                  config::Node::from(h.intervals * h.dt_max).text() + " (" +
                  std::to_string(h.intervals) + " intervals of dt_bounds)"};
  }
  return {};
}

// The formulas of one linkage: prev.NAME, next.NAME, a bare NAME (= prev.NAME) and constants.
class LinkScope {
 public:
  LinkScope(const PhaseSetup& prev, const PhaseSetup& next, const Linkage& link)
      : prev_(prev), next_(next) {
    const auto& ps = prev.setup.problem->states();
    const auto& ns = next.setup.problem->states();
    for (int i = 0; i < ps.size(); ++i) names_["prev." + ps[i].name] = link.prev_x[i];
    for (int i = 0; i < ns.size(); ++i) names_["next." + ns[i].name] = link.next_x[i];
    for (int i = 0; i < ps.size(); ++i) names_.emplace(ps[i].name, link.prev_x[i]);
  }
  void constant(const std::string& name, double value) {
    names_[name] = sym::Expr::constant(value);
    constants_.push_back(name);
  }
  bool known(const std::string& name) const { return names_.count(name) != 0; }

  sym::Expr parse(const config::Node& node, const std::string& key) const {
    if (!node.is_scalar() || node.text().empty())
      throw ConfigError(node.location(), key,
                        "expected a formula (a string), got " +
                            (node.is_scalar() ? std::string("an empty string") : node.describe()));
    auto lookup = [&](std::string_view name) -> std::optional<sym::Expr> {
      const auto it = names_.find(std::string(name));
      if (it == names_.end()) return std::nullopt;
      return it->second;
    };
    try {
      return sym::parse(node.text(), lookup);
    } catch (const sym::ParseError& e) {
      config::Location at = node.location();
      if (at.column > 0) at.column += (node.quoted() ? 1 : 0) + e.column() - 1;
      std::string why = e.variable().empty() ? e.reason() : "unknown symbol '" + e.variable() + "'";
      why += " at column " + std::to_string(e.column()) + " of the formula '" + node.text() + "'";
      if (!e.variable().empty())
        why += "; known: prev.NAME for the final states of phase '" + prev_.name + "' (" +
               join(prev_.setup.problem->states().names()) + "), next.NAME for the initial ones " +
               "of phase '" + next_.name + "' (" + join(next_.setup.problem->states().names()) +
               ")" + (constants_.empty() ? std::string() : ", constants " + join(constants_));
      throw ConfigError(at, key, why);
    }
  }

 private:
  const PhaseSetup& prev_;
  const PhaseSetup& next_;
  std::map<std::string, sym::Expr> names_;
  std::vector<std::string> constants_;
};

Schema linkage_schema() {
  return {Option::string_vector("between", 2)
              .required()
              .doc("The two consecutive phases linked, by name: [previous, next]"),
          Option::string_vector("continuity")
              .doc("States kept continuous (default: every state of both phases, but the jumped "
                   "ones); [] for none"),
          Option::any("constants").doc("Named numbers for the formulas {name: value}"),
          Option::any("jump").doc(
              "{state: formula}: the next phase's initial value, a formula of the previous "
              "phase's final values (prev.NAME or NAME) and constants"),
          Option::any("constraints")
              .doc("Formulas over prev.NAME and next.NAME: a comparison ('next.v >= prev.v'), or "
                   "{formula, lower, upper, equals}")};
}

Schema constraint_schema() {
  return {Option::any("formula").required().doc("The constrained formula"),
          Option::real("lower").doc("Lower bound (default -inf)"),
          Option::real("upper").doc("Upper bound (default +inf)"),
          Option::real("equals").doc("Value of an equality")};
}

bool is_comparison(sym::Op op) {
  return op == sym::Op::Lt || op == sym::Op::Le || op == sym::Op::Eq;
}

// A comparison formula as g and bounds (a <= b: a - b <= 0; constants moved to the bounds).
Linkage::Row comparison_row(const sym::Expr& c) {
  const sym::Expr a = c.dep(0), b = c.dep(1);
  const bool eq = c.op() == sym::Op::Eq;
  Linkage::Row r{"constraint", a - b, eq ? 0.0 : -ocp::inf, 0.0};
  if (b.is_constant() && !a.is_constant()) {
    r.g = a;
    r.upper = b.value();
    r.lower = eq ? r.upper : -ocp::inf;
  } else if (a.is_constant() && !b.is_constant()) {
    r.g = b;
    r.lower = a.value();
    r.upper = eq ? r.lower : ocp::inf;
  }
  return r;
}

Linkage build_link(const PhasedProblem& pp, int prev, const config::Options* spec) {
  const PhaseSetup& a = pp.phases[static_cast<std::size_t>(prev)];
  const PhaseSetup& b = pp.phases[static_cast<std::size_t>(prev + 1)];
  const ocp::VariableSet& as = a.setup.problem->states();
  const ocp::VariableSet& bs = b.setup.problem->states();
  Linkage link;
  link.prev = prev;
  link.prev_x.resize(as.size());
  link.next_x.resize(bs.size());
  for (int i = 0; i < as.size(); ++i) link.prev_x[i] = sym::Expr::symbol("prev." + as[i].name);
  for (int i = 0; i < bs.size(); ++i) link.next_x[i] = sym::Expr::symbol("next." + bs[i].name);
  LinkScope scope(a, b, link);
  auto not_a_state = [&](const PhaseSetup& p, const std::string& name) {
    return "'" + name + "' is not a state of phase '" + p.name +
           "' (its states: " + join(p.setup.problem->states().names()) + ")";
  };

  std::vector<bool> jumped(static_cast<std::size_t>(bs.size()), false);
  if (spec && spec->has("constants")) {
    const config::Node n = spec->get<config::Node>("constants");
    if (!n.is_null() && !n.is_map())
      spec->fail("constants", "expected a map {name: value}, got " + n.describe());
    for (const auto& e : n.entries()) {
      const std::string k = config::join_key(spec->path("constants"), e.key);
      if (scope.known(e.key))
        throw ConfigError(e.key_location, k, "'" + e.key + "' is already a state's name");
      const sym::Expr v = scope.parse(e.value, k);
      if (!v.is_constant())
        throw ConfigError(e.value.location(), k,
                          "a constant must be a number or a formula of earlier constants");
      scope.constant(e.key, v.value());
    }
  }
  if (spec && spec->has("jump")) {
    const config::Node n = spec->get<config::Node>("jump");
    if (!n.is_null() && !n.is_map())
      spec->fail("jump", "expected a map {state: formula}, got " + n.describe());
    for (const auto& e : n.entries()) {
      const std::string k = config::join_key(spec->path("jump"), e.key);
      const int j = bs.find(e.key);
      if (j < 0) throw ConfigError(e.key_location, k, not_a_state(b, e.key));
      if (jumped[static_cast<std::size_t>(j)])
        throw ConfigError(e.key_location, k, "a second jump for '" + e.key + "'");
      jumped[static_cast<std::size_t>(j)] = true;
      link.rows.push_back({"jump", link.next_x[j] - scope.parse(e.value, k), 0.0, 0.0});
    }
  }
  if (spec && spec->has("continuity")) {
    const auto names = spec->get<std::vector<std::string>>("continuity");
    for (const auto& name : names) {
      const int i = as.find(name), j = bs.find(name);
      if (i < 0) spec->fail("continuity", not_a_state(a, name));
      if (j < 0) spec->fail("continuity", not_a_state(b, name));
      if (jumped[static_cast<std::size_t>(j)])
        spec->fail("continuity", "'" + name + "' has a jump; it cannot also be continuous");
      link.rows.push_back({"continuity", link.next_x[j] - link.prev_x[i], 0.0, 0.0});
    }
  } else {
    for (int j = 0; j < bs.size(); ++j) {
      const int i = as.find(bs[j].name);
      if (i >= 0 && !jumped[static_cast<std::size_t>(j)])
        link.rows.push_back({"continuity", link.next_x[j] - link.prev_x[i], 0.0, 0.0});
    }
  }
  if (spec && spec->has("constraints")) {
    const config::Node n = spec->get<config::Node>("constraints");
    if (!n.is_null() && !n.is_sequence())
      spec->fail("constraints", "expected a list of constraints, got " + n.describe());
    for (std::size_t c = 0; c < n.items().size(); ++c) {
      const config::Node& item = n.items()[c];
      const std::string k = config::index_key(spec->path("constraints"), c);
      if (item.is_scalar()) {
        const sym::Expr e = scope.parse(item, k);
        if (!is_comparison(e.op()))
          throw ConfigError(item.location(), k,
                            "a constraint needs a comparison ('next.v >= prev.v', '==', '<=') or "
                            "the form {formula, lower, upper, equals}");
        link.rows.push_back(comparison_row(e));
        continue;
      }
      const config::Options o = config::validate(item, constraint_schema(), k);
      const sym::Expr g = scope.parse(o.get<config::Node>("formula"), o.path("formula"));
      const bool eq = o.has("equals");
      if (eq && (o.has("lower") || o.has("upper")))
        o.fail("equals", "give either 'equals' or 'lower'/'upper', not both");
      if (!eq && !o.has("lower") && !o.has("upper"))
        o.fail("formula", "needs 'lower', 'upper' or 'equals'");
      Linkage::Row r{"constraint", g, -ocp::inf, ocp::inf};
      if (eq) r.lower = r.upper = o.get<double>("equals");
      if (o.has("lower")) r.lower = o.get<double>("lower");
      if (o.has("upper")) r.upper = o.get<double>("upper");
      if (r.lower > r.upper) o.fail("lower", "lower bound > upper bound");
      link.rows.push_back(r);
    }
  }
  return link;
}

Schema phased_schema() {
  Schema solver{Option::string("plugin").doc("Name of the plugin"),
                Option::any("options").doc("The plugin's options")};
  return {Option::any("phases").required().doc("The phases, in time order"),
          Option::list("linkage", linkage_schema()).doc("Rows between consecutive phases"),
          Option::map("solver", solver).doc("The NLP solver plugin"),
          Option::any("output").doc("Free-form settings of the tools (plots, viewer)")};
}

}  // namespace

Setup build_phased_setup(config::Node document, plugin::Registry& registry) {
  Setup s;
  s.config = document;
  for (const char* k : per_phase_keys)
    if (const config::MapEntry* e = document.find_entry(k))
      throw ConfigError(
          e->key_location, k,
          std::string("a problem with 'phases' has '") + k + "' in each phase, not at the top");
  const config::Options top = config::validate(document, phased_schema());
  const config::Node& list = *document.find("phases");
  if (!list.is_sequence() || list.items().empty())
    throw ConfigError(list.location(), "phases",
                      "expected a list of phases (each a problem with its own model, horizon, "
                      "terms and transcription), got " +
                          (list.is_sequence() ? std::string("an empty list") : list.describe()));
  auto pp = std::make_shared<PhasedProblem>();
  for (std::size_t i = 0; i < list.items().size(); ++i) {
    const config::Node& item = list.items()[i];
    const std::string key = config::index_key("phases", i);
    if (!item.is_map())
      throw ConfigError(item.location(), key, "expected a map (a phase), got " + item.describe());
    config::Node doc = item;
    PhaseSetup ph;
    ph.key = key;
    const config::MapEntry* name = item.find_entry("name");
    if (!name || !name->value.is_scalar() || name->value.text().empty())
      throw ConfigError(name ? name->value.location() : item.location(),
                        config::join_key(key, "name"), "every phase needs a name (a string)");
    ph.name = name->value.text();
    if (pp->find(ph.name) >= 0)
      throw ConfigError(name->value.location(), config::join_key(key, "name"),
                        "a second phase named '" + ph.name + "'");
    if (ph.name.find_first_of(".>[] ") != std::string::npos)
      throw ConfigError(name->value.location(), config::join_key(key, "name"),
                        "a phase's name cannot hold '.', '>', '[', ']' or blanks");
    if (const config::MapEntry* st = item.find_entry("start")) {
      const std::optional<double> v = ocp::parse_number(st->value);
      if (!v || !std::isfinite(*v))
        throw ConfigError(
            st->value.location(), config::join_key(key, "start"),
            "expected a number (the phase's start time), got " +
                (st->value.is_scalar() ? "'" + st->value.text() + "'" : st->value.describe()));
      ph.start = *v;
    }
    for (const char* k : {"phases", "solver", "linkage"})
      if (const config::MapEntry* e = item.find_entry(k))
        throw ConfigError(e->key_location, config::join_key(key, k),
                          std::string("'") + k + "' belongs at the top of a phased problem");
    doc.erase("name");
    doc.erase("start");
    try {
      ph.setup = build_setup(std::move(doc), registry);
    } catch (const ConfigError& e) {
      throw under(e, key);
    }
    for (auto& use : ph.setup.plugins) {
      use.role = config::join_key(key, use.role);
      s.plugins.push_back(use);
    }
    pp->phases.push_back(std::move(ph));
  }

  // Linkage: the given specs, then continuity for every other pair.
  std::vector<const config::Options*> specs(pp->phases.size(), nullptr);
  std::vector<config::Options> given;
  if (top.has("linkage")) given = top.get<std::vector<config::Options>>("linkage");
  for (const config::Options& spec : given) {
    const auto between = spec.get<std::vector<std::string>>("between");
    const int a = pp->find(between[0]), b = pp->find(between[1]);
    std::vector<std::string> names;
    for (const auto& p : pp->phases) names.push_back(p.name);
    for (int k = 0; k < 2; ++k)
      if ((k == 0 ? a : b) < 0)
        spec.fail("between", "no phase is named '" + between[static_cast<std::size_t>(k)] +
                                 "'; the phases are " + join(names));
    if (b != a + 1)
      spec.fail("between", "'" + between[0] + "' and '" + between[1] +
                               "' are not consecutive phases (in order: " + join(names) + ")");
    if (specs[static_cast<std::size_t>(a)])
      spec.fail("between",
                "a second linkage between '" + between[0] + "' and '" + between[1] + "'");
    specs[static_cast<std::size_t>(a)] = &spec;
  }
  for (std::size_t i = 0; i + 1 < pp->phases.size(); ++i)
    pp->links.push_back(build_link(*pp, static_cast<int>(i), specs[i]));

  // Time: every phase starts where the previous ends; a fixed start must be reachable.
  pp->start = pp->phases.front().start.value_or(0.0);
  double known = pp->start;
  std::size_t since = 0;
  for (std::size_t i = 1; i < pp->phases.size(); ++i) {
    const PhaseSetup& ph = pp->phases[i];
    if (!ph.start) continue;
    double lo = 0, hi = 0;
    std::string how;
    for (std::size_t j = since; j < i; ++j) {
      const Duration d = duration_of(pp->phases[j].setup.problem->horizon());
      lo += d.lo;
      hi += d.hi;
      how +=
          (how.empty() ? "" : ", ") + std::string("phase '") + pp->phases[j].name + "' " + d.text;
    }
    const double want = *ph.start - known;
    const double tol = 1e-12 * std::max(1.0, std::abs(want));
    const config::MapEntry* st = list.items()[i].find_entry("start");
    if (want < lo - tol || want > hi + tol)
      throw ConfigError(st->value.location(), config::join_key(ph.key, "start"),
                        "the phases' times cannot chain: phase '" + ph.name + "' starts at " +
                            st->value.text() + ", " + config::Node::from(want).text() +
                            " after phase '" + pp->phases[since].name + "' starts (at " +
                            config::Node::from(known).text() + "), but " + how);
    if (hi > lo) pp->chains.push_back({static_cast<int>(since), static_cast<int>(i) - 1, want});
    known = *ph.start;
    since = i;
  }
  if (document.find("solver")) try {
      const config::Options sec = top.get<config::Options>("solver");
      if (!sec.has("plugin"))
        throw sec.error("plugin", "missing required key 'plugin' (the name of the solver plugin)");
      const std::string name = sec.get<std::string>("plugin");
      const plugin::PluginInfo& info = registry.find(nlp::Solver::plugin_kind, name);
      s.solver = registry.create<nlp::Solver>(
          nlp::Solver::plugin_kind, name,
          sec.has("options") ? sec.get<config::Node>("options") : config::Node{},
          sec.path("options"));
      s.plugins.push_back({"solver", info.kind, info.name, info.version, info.path.string()});
    } catch (const plugin::PluginError& e) {
      throw top.get<config::Options>("solver").error("plugin", e.what());
    }
  s.phased = pp;
  return s;
}

// ---- the phased NLP -----------------------------------------------------------------------------

namespace {

class PhasedNlp final : public nlp::StagedProblem {
 public:
  using StagedProblem::StagedProblem;
  std::string stage_structure_error() const override {
    return "a phased problem publishes no stage structure (its phases' states differ and the "
           "linkage couples their boundaries)";
  }
};

// A phase's variable blocks by name (ocp/transcription.hpp: x_k, u_k, c_k, p).
class VarBlocks {
 public:
  VarBlocks(ocp::Discretization& d, std::string phase) : phase_(std::move(phase)) {
    for (const auto& b : d.nlp().variable_blocks()) blocks_.emplace(b.name, b);
  }
  const nlp::Block& operator()(const std::string& name) const {
    const auto it = blocks_.find(name);
    if (it == blocks_.end())
      throw std::invalid_argument("phase '" + phase_ +
                                  "': its transcription has no variable block '" + name +
                                  "' (ocp/transcription.hpp names x_k, u_k, p)");
    return it->second;
  }

 private:
  std::string phase_;
  std::map<std::string, nlp::Block> blocks_;
};

}  // namespace

namespace {
// guess.fit_controls of one problem (phase "" for a problem without phases), its report appended
// to fits if given; a refusal names the key and the phase.
void fit_if_asked(const Setup& setup, nlp::StagedProblem& nlp, const std::string& phase,
                  std::vector<GuessFit>* fits) {
  if (!setup.fit_controls) return;
  try {
    nlp::ControlFitOptions fo;
    fo.margin = setup.fit_margin;
    GuessFit f{phase, fit_guess_controls(*setup.problem, nlp, fo)};
    if (fits) fits->push_back(std::move(f));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument((phase.empty() ? "" : "phase '" + phase + "': ") +
                                "guess.fit_controls: " + e.what());
  }
}
}  // namespace

PhasedDiscretization::PhasedDiscretization(const PhasedProblem& pp, std::vector<GuessFit>* fits)
    : start_(pp.start) {
  int n_var = 0;
  for (const PhaseSetup& ph : pp.phases) {
    Part part;
    part.name = ph.name;
    part.disc = ph.setup.transcription->transcribe(*ph.setup.problem, ph.setup.integrator);
    fit_if_asked(ph.setup, part.disc->nlp(), ph.name, fits);
    part.var_offset = n_var;
    part.n_var = part.disc->nlp().n_var();
    part.n_con = part.disc->nlp().n_con();
    n_var += part.n_var;
    parts_.push_back(std::move(part));
  }
  nlp_ = std::make_unique<PhasedNlp>(n_var);
  for (Part& part : parts_)
    part.row_offset = nlp_->append(part.disc->nlp(), part.var_offset, part.name + ".");
  linkage_row0_ = nlp_->n_con();

  for (const Linkage& link : pp.links) {
    const Part& a = parts_[static_cast<std::size_t>(link.prev)];
    const Part& b = parts_[static_cast<std::size_t>(link.prev) + 1];
    const int N = pp.phases[static_cast<std::size_t>(link.prev)].setup.problem->horizon().intervals;
    const nlp::Block xa = VarBlocks(*a.disc, a.name)("x_" + std::to_string(N));
    const nlp::Block xb = VarBlocks(*b.disc, b.name)("x_0");
    std::vector<int> vars;
    for (int i = 0; i < xa.size; ++i) vars.push_back(a.var_offset + xa.offset + i);
    for (int i = 0; i < xb.size; ++i) vars.push_back(b.var_offset + xb.offset + i);
    sym::VectorX z(link.prev_x.size() + link.next_x.size());
    z << link.prev_x, link.next_x;
    for (const char* family : {"continuity", "jump", "constraint"}) {
      std::vector<sym::Expr> g;
      std::vector<double> lo, hi;
      for (const auto& r : link.rows)
        if (r.family == family) {
          g.push_back(r.g);
          lo.push_back(r.lower);
          hi.push_back(r.upper);
        }
      if (g.empty()) continue;
      sym::VectorX gv(static_cast<Eigen::Index>(g.size()));
      for (std::size_t i = 0; i < g.size(); ++i) gv[static_cast<Eigen::Index>(i)] = g[i];
      const int block = nlp_->add_block(a.name + ">" + b.name + "." + family, z, {}, nullptr, gv);
      nlp_->add_instance(block, vars, {}, lo, hi);
    }
  }
  for (const TimeChain& c : pp.chains) {
    std::vector<int> vars;
    for (int p = c.first; p <= c.last; ++p) {
      const Part& part = parts_[static_cast<std::size_t>(p)];
      const ocp::Problem& prob = *pp.phases[static_cast<std::size_t>(p)].setup.problem;
      const ocp::Horizon& h = prob.horizon();
      if (h.mode == ocp::TimeMode::free) {
        vars.push_back(part.var_offset + VarBlocks(*part.disc, part.name)("p").offset +
                       prob.parameters().index("T"));
      } else if (h.mode == ocp::TimeMode::per_interval) {
        const VarBlocks blocks(*part.disc, part.name);
        for (int k = 0; k < h.intervals; ++k) {
          const nlp::Block& u = blocks("u_" + std::to_string(k));
          vars.push_back(part.var_offset + u.offset + u.size - 1);  // dt is the last control
        }
      }
    }
    const sym::VectorX z = sym::symbols("duration", static_cast<int>(vars.size()));
    sym::VectorX g(1);
    g[0] = z.sum();
    const int block = nlp_->add_block("time.chain", z, {}, nullptr, g);
    // Fixed phases in the span contribute their T to the target, not a variable.
    double fixed = 0;
    for (int p = c.first; p <= c.last; ++p) {
      const ocp::Horizon& h = pp.phases[static_cast<std::size_t>(p)].setup.problem->horizon();
      if (h.mode == ocp::TimeMode::fixed) fixed += h.T;
    }
    nlp_->add_instance(block, vars, {}, {c.duration - fixed}, {c.duration - fixed});
  }
  nlp_->finalize();
}

std::vector<ocp::Trajectories> PhasedDiscretization::phase_trajectories(
    std::span<const double> z) const {
  if (static_cast<int>(z.size()) != nlp_->n_var())
    throw std::invalid_argument("phased problem: a decision vector of " + std::to_string(z.size()) +
                                " entries, the NLP has " + std::to_string(nlp_->n_var()));
  std::vector<ocp::Trajectories> out;
  double t0 = start_;
  for (const Part& part : parts_) {
    ocp::Trajectories t = part.disc->trajectories(
        z.subspan(static_cast<std::size_t>(part.var_offset), static_cast<std::size_t>(part.n_var)));
    const double first = t.time.empty() ? 0.0 : t.time.front();
    for (double& v : t.time) v += t0 - first;
    if (!t.time.empty()) t0 = t.time.back();
    out.push_back(std::move(t));
  }
  return out;
}

ocp::Trajectories PhasedDiscretization::trajectories(std::span<const double> z) const {
  const std::vector<ocp::Trajectories> ph = phase_trajectories(z);
  ocp::Trajectories j;
  auto add_names = [](std::vector<std::string>& into, const std::vector<std::string>& from) {
    for (const auto& n : from)
      if (std::find(into.begin(), into.end(), n) == into.end()) into.push_back(n);
  };
  Eigen::Index nodes = 0;
  for (const auto& t : ph) {
    add_names(j.state_names, t.state_names);
    add_names(j.control_names, t.control_names);
    nodes += t.x.cols();
  }
  j.x = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(j.state_names.size()), nodes, nan);
  j.u = Eigen::MatrixXd::Constant(static_cast<Eigen::Index>(j.control_names.size()),
                                  std::max<Eigen::Index>(nodes - 1, 0), nan);
  auto index = [](const std::vector<std::string>& names, const std::string& n) {
    return static_cast<Eigen::Index>(std::find(names.begin(), names.end(), n) - names.begin());
  };
  Eigen::Index col = 0;
  std::vector<double> p;
  for (std::size_t k = 0; k < ph.size(); ++k) {
    const auto& t = ph[k];
    j.time.insert(j.time.end(), t.time.begin(), t.time.end());
    for (std::size_t i = 0; i < t.state_names.size(); ++i)
      j.x.block(index(j.state_names, t.state_names[i]), col, 1, t.x.cols()) =
          t.x.row(static_cast<Eigen::Index>(i));
    for (std::size_t i = 0; i < t.control_names.size(); ++i)
      j.u.block(index(j.control_names, t.control_names[i]), col, 1, t.u.cols()) =
          t.u.row(static_cast<Eigen::Index>(i));
    for (std::size_t i = 0; i < t.parameter_names.size(); ++i) {
      j.parameter_names.push_back(parts_[k].name + "." + t.parameter_names[i]);
      p.push_back(t.p[static_cast<Eigen::Index>(i)]);
    }
    col += t.x.cols();
  }
  j.p = Eigen::Map<const Eigen::VectorXd>(p.data(), static_cast<Eigen::Index>(p.size()));
  return j;
}

std::unique_ptr<ocp::Discretization> transcribe(const Setup& setup, std::vector<GuessFit>* fits) {
  if (setup.phased) return std::make_unique<PhasedDiscretization>(*setup.phased, fits);
  if (!setup.transcription || !setup.problem)
    throw std::invalid_argument("run::transcribe: the setup has no problem");
  auto disc = setup.transcription->transcribe(*setup.problem, setup.integrator);
  fit_if_asked(setup, disc->nlp(), "", fits);
  return disc;
}

nlohmann::json phase_summary(const ocp::Discretization& disc) {
  const auto* pd = dynamic_cast<const PhasedDiscretization*>(&disc);
  if (!pd) return nlohmann::json::object();
  nlohmann::json phases = nlohmann::json::array();
  for (const auto& part : pd->parts())
    phases.push_back({{"name", part.name},
                      {"variables", part.n_var},
                      {"constraints", part.n_con},
                      {"first_variable", part.var_offset},
                      {"first_row", part.row_offset}});
  return {{"phases", phases},
          {"linkage_rows", pd->linkage_rows()},
          {"first_linkage_row", pd->linkage_row_offset()}};
}

}  // namespace belay::run
