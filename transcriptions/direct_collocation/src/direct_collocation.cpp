#include "belay/transcriptions/direct_collocation.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace belay::transcriptions {

namespace {

using ocp::TimeMode;
using sym::Expr;
using sym::VectorX;

[[noreturn]] void fail(const std::string& why) {
  throw std::invalid_argument("direct_collocation: " + why);
}

// Stacks several symbol vectors into one.
VectorX stack(const std::vector<const VectorX*>& parts) {
  Eigen::Index total = 0;
  for (const VectorX* v : parts) total += v->size();
  VectorX out(total);
  Eigen::Index at = 0;
  for (const VectorX* v : parts) {
    out.segment(at, v->size()) = *v;
    at += v->size();
  }
  return out;
}

std::vector<Expr> entries(const VectorX& v) {
  return {v.data(), v.data() + v.size()};
}

std::string list_names(const std::vector<std::string>& names) {
  if (names.empty()) return "(none)";
  std::string out = names.front();
  for (std::size_t i = 1; i < names.size(); ++i) out += ", " + names[i];
  return out;
}

// The components a box names: one by its full name, or all entries of a vector base name.
std::vector<int> box_targets(const ocp::VariableSet& set, const std::string& name) {
  if (const int i = set.find(name); i >= 0) return {i};
  if (set.find(name + "[0]") >= 0) return set.indices(name);
  return {};
}

// One traced term variant, ready to instantiate.
struct TracedTerm {
  int node_block = -1;     // cost and/or rows on [x, u, p]
  int running_block = -1;  // the running cost's quadrature over the interval
  std::vector<double> lower, upper;
};

class Builder {
 public:
  Builder(const ocp::Problem& problem, CollocationMethod method, int degree)
      : pb_(problem), model_(problem.model()), hz_(problem.horizon()), method_(method) {
    if (method_ == CollocationMethod::radau) {
      scheme_ = radau_scheme(degree);
      for (int j = 1; j < degree; ++j)
        inner_tau_.push_back(scheme_.tau[static_cast<std::size_t>(j)]);
    } else {
      inner_tau_ = {0.5};
    }
    L_.intervals = hz_.intervals;
    L_.nx = problem.states().size();
    L_.nu_model = problem.controls().size();
    L_.dt_control = hz_.mode == TimeMode::per_interval;
    L_.nu = L_.nu_model + (L_.dt_control ? 1 : 0);
    L_.np = problem.parameters().size();
    L_.n_inner = static_cast<int>(inner_tau_.size());
    if (L_.nx < 1) fail("the model '" + model_.name() + "' has no states");
    if (hz_.mode == TimeMode::free) {
      T_index_ = problem.parameters().find("T");
      if (T_index_ < 0)
        fail("the horizon is free but the problem has no parameter 'T' (call set_horizon)");
    }
    if (L_.dt_control && problem.controls().find("dt") >= 0)
      fail("the model has a control named 'dt', which clashes with the per-interval time step");
    nlp_ = std::make_unique<nlp::StagedProblem>(L_.n_var());
    lb_.assign(static_cast<std::size_t>(L_.n_var()), 0.0);
    ub_ = lb_;
    guess_ = lb_;
  }

  std::unique_ptr<CollocationDiscretization> build() {
    declare_variables();
    if (method_ == CollocationMethod::hermite_simpson)
      hermite_simpson_defects();
    else
      radau_defects();
    if (hz_.dt_per_action) equal_dt_per_action();
    for (const auto& term : pb_.terms()) place_term(*term);
    apply_term_boxes();
    for (int v = 0; v < L_.n_var(); ++v) {
      const auto i = static_cast<std::size_t>(v);
      nlp_->set_bounds(v, lb_[i], ub_[i]);
      nlp_->set_guess(v, std::clamp(guess_[i], lb_[i], ub_[i]));
    }
    nlp_->finalize();
    std::vector<std::string> controls = pb_.controls().names();
    if (L_.dt_control) controls.emplace_back("dt");
    return std::make_unique<CollocationDiscretization>(
        std::move(nlp_), L_, inner_tau_, hz_, T_index_, pb_.states().names(), std::move(controls),
        pb_.parameters().names());
  }

 private:
  // Symbols of one interval: z = [x_k, u_k, c_k (inner points), x_{k+1}, p].
  struct IntervalSymbols {
    VectorX x, u, xn, p;
    std::vector<VectorX> inner;
    VectorX z() const {
      std::vector<const VectorX*> parts{&x, &u};
      for (const VectorX& c : inner) parts.push_back(&c);
      parts.push_back(&xn);
      parts.push_back(&p);
      return stack(parts);
    }
    // The state points of the interval in time order: x_k, inner..., x_{k+1}.
    std::vector<const VectorX*> points() const {
      std::vector<const VectorX*> out{&x};
      for (const VectorX& c : inner) out.push_back(&c);
      out.push_back(&xn);
      return out;
    }
  };

  IntervalSymbols interval_symbols(VectorX x, VectorX u, VectorX p) const {
    IntervalSymbols s{std::move(x), std::move(u), sym::symbols("x_next", L_.nx), std::move(p), {}};
    for (int j = 0; j < L_.n_inner; ++j)
      s.inner.push_back(sym::symbols("xc" + std::to_string(j), L_.nx));
    return s;
  }

  // Global indices of an interval's z, in the order of IntervalSymbols::z().
  std::vector<int> interval_vars(int k) const {
    std::vector<int> v;
    auto add = [&v](int first, int n) {
      for (int i = 0; i < n; ++i) v.push_back(first + i);
    };
    add(L_.x(k), L_.nx);
    add(L_.u(k), L_.nu);
    add(L_.inner(k, 0), L_.n_inner * L_.nx);
    add(L_.x(k + 1), L_.nx);
    add(L_.p(), L_.np);
    return v;
  }

  // The interval's length as an expression of its u (with dt) and p symbols.
  Expr step(const VectorX& u, const VectorX& p) const {
    switch (hz_.mode) {
      case TimeMode::fixed:
        return Expr(hz_.T / hz_.intervals);
      case TimeMode::free:
        return p[T_index_] / static_cast<double>(hz_.intervals);
      case TimeMode::per_interval:
        return u[L_.nu_model];
    }
    return Expr(0.0);
  }

  VectorX rhs(const VectorX& x, const VectorX& u) const {
    VectorX f = model_.dynamics(x, u.head(L_.nu_model));
    if (f.size() != L_.nx)
      fail("the dynamics of model '" + model_.name() + "' have " + std::to_string(f.size()) +
           " entries for " + std::to_string(L_.nx) + " states");
    return f;
  }

  void declare_variables() {
    const auto& xs = pb_.states();
    const auto& us = pb_.controls();
    const auto& ps = pb_.parameters();
    const auto& g = pb_.guess();
    auto node_guess = [&](int k, int i) {
      return g.x.empty() ? xs[i].guess
                         : g.x[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)];
    };
    auto set = [this](int v, double lo, double hi, double guess) {
      const auto i = static_cast<std::size_t>(v);
      lb_[i] = lo;
      ub_[i] = hi;
      guess_[i] = guess;
    };
    const int N = L_.intervals;
    for (int k = 0; k <= N; ++k) {
      for (int i = 0; i < L_.nx; ++i) set(L_.x(k) + i, xs[i].lower, xs[i].upper, node_guess(k, i));
      nlp_->add_variable_block({"x_" + std::to_string(k), L_.x(k), L_.nx});
      if (k == N) break;
      for (int i = 0; i < L_.nu_model; ++i)
        set(L_.u(k) + i, us[i].lower, us[i].upper,
            g.u.empty() ? us[i].guess
                        : g.u[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)]);
      if (L_.dt_control) set(L_.dt(k), hz_.dt_min, hz_.dt_max, hz_.dt_guess);
      if (L_.nu > 0) nlp_->add_variable_block({"u_" + std::to_string(k), L_.u(k), L_.nu});
      for (int j = 0; j < L_.n_inner; ++j) {
        const double a = inner_tau_[static_cast<std::size_t>(j)];
        for (int i = 0; i < L_.nx; ++i)
          set(L_.inner(k, j) + i, xs[i].lower, xs[i].upper,
              (1 - a) * node_guess(k, i) + a * node_guess(k + 1, i));
      }
      if (L_.n_inner > 0)
        nlp_->add_variable_block({"c_" + std::to_string(k), L_.inner(k, 0), L_.n_inner * L_.nx});
    }
    for (int i = 0; i < L_.np; ++i) set(L_.p() + i, ps[i].lower, ps[i].upper, ps[i].guess);
    if (L_.np > 0) nlp_->add_variable_block({"p", L_.p(), L_.np});
  }

  void instantiate_defects(int block) {
    const std::vector<double> zero(static_cast<std::size_t>(nlp_rows_of_block_), 0.0);
    for (int k = 0; k < L_.intervals; ++k)
      nlp_->add_instance(block, interval_vars(k), {}, zero, zero);
  }

  void hermite_simpson_defects() {
    const IntervalSymbols s = interval_symbols(sym::symbols("x", L_.nx), sym::symbols("u", L_.nu),
                                               sym::symbols("p", L_.np));
    const Expr h = step(s.u, s.p);
    const VectorX& xm = s.inner[0];
    const VectorX f0 = rhs(s.x, s.u), fm = rhs(xm, s.u), f1 = rhs(s.xn, s.u);
    const VectorX simpson = s.xn - s.x - (h / 6.0) * (f0 + 4.0 * fm + f1);
    const VectorX midpoint = xm - 0.5 * (s.x + s.xn) - (h / 8.0) * (f0 - f1);
    const VectorX z = s.z();
    nlp_rows_of_block_ = L_.nx;
    instantiate_defects(nlp_->add_block("simpson_defect", z, VectorX(0), nullptr, simpson));
    instantiate_defects(nlp_->add_block("hermite_midpoint", z, VectorX(0), nullptr, midpoint));
  }

  void radau_defects() {
    const IntervalSymbols s = interval_symbols(sym::symbols("x", L_.nx), sym::symbols("u", L_.nu),
                                               sym::symbols("p", L_.np));
    const Expr h = step(s.u, s.p);
    const auto pts = s.points();
    const int d = scheme_.degree;
    VectorX g(static_cast<Eigen::Index>(d) * L_.nx);
    for (int j = 1; j <= d; ++j) {
      VectorX slope = VectorX::Constant(L_.nx, Expr(0.0));
      for (int i = 0; i <= d; ++i)
        slope += scheme_.D(j - 1, i) * (*pts[static_cast<std::size_t>(i)]);
      g.segment(static_cast<Eigen::Index>(j - 1) * L_.nx, L_.nx) =
          slope - h * rhs(*pts[static_cast<std::size_t>(j)], s.u);
    }
    nlp_rows_of_block_ = d * L_.nx;
    instantiate_defects(nlp_->add_block("radau_collocation", s.z(), VectorX(0), nullptr, g));
  }

  // Intervals of one schedule span share one length: dt_{k+1} - dt_k = 0.
  void equal_dt_per_action() {
    if (!L_.dt_control) fail("dt_per_action needs a per_interval horizon");
    if (pb_.schedule().empty()) fail("dt_per_action needs a schedule");
    const VectorX z = sym::symbols("dt", 2);
    VectorX g(1);
    g[0] = z[1] - z[0];
    const int block = nlp_->add_block("dt_per_action", z, VectorX(0), nullptr, g);
    for (const auto& span : pb_.schedule().spans())
      for (int k = span.first_interval + 1; k < span.first_interval + span.n_intervals; ++k)
        nlp_->add_instance(block, {L_.dt(k - 1), L_.dt(k)}, {}, {0.0}, {0.0});
  }

  // The running cost L (traced at the node's x, u) integrated over the interval by the method's
  // quadrature, as an expression of the interval's symbols.
  Expr quadrature(const Expr& L, const IntervalSymbols& s) const {
    const Expr h = step(s.u, s.p);
    const std::vector<Expr> from = entries(s.x);
    auto at = [&](const VectorX& x) { return sym::substitute({L}, from, entries(x))[0]; };
    if (method_ == CollocationMethod::hermite_simpson)
      return (h / 6.0) * (L + 4.0 * at(s.inner[0]) + at(s.xn));
    const auto pts = s.points();
    Expr sum(0.0);
    for (int j = 1; j <= scheme_.degree; ++j)
      sum = sum + scheme_.weights[static_cast<std::size_t>(j) - 1] *
                      at(*pts[static_cast<std::size_t>(j)]);
    return h * sum;
  }

  TracedTerm trace(const ocp::Term& term, bool with_controls, const std::string& what) {
    const VectorX x = sym::symbols("x", L_.nx);
    const VectorX u = with_controls ? sym::symbols("u", L_.nu) : VectorX(0);
    const VectorX p = sym::symbols("p", L_.np);
    ocp::Stage st;
    st.model = &model_;
    st.states = &pb_.states();
    st.controls = &pb_.controls();
    st.parameters = &pb_.parameters();
    st.x = x;
    st.p = p;
    st.params = sym::symbols("s", term.n_stage_params());
    st.u = with_controls ? VectorX(u.head(L_.nu_model)) : VectorX(0);
    st.dt = with_controls ? step(u, p) : Expr(0.0);
    ocp::TermOutput out;
    try {
      out = term.build(st);
    } catch (const std::exception& e) {
      fail(what + ": " + e.what());
    }
    const std::size_t rows = static_cast<std::size_t>(out.rows.g.size());
    if (out.rows.lower.size() != rows || out.rows.upper.size() != rows)
      fail(what + ": " + std::to_string(rows) + " rows with " +
           std::to_string(out.rows.lower.size()) + " lower and " +
           std::to_string(out.rows.upper.size()) + " upper bounds");
    for (std::size_t r = 0; r < rows; ++r)
      if (!(out.rows.lower[r] <= out.rows.upper[r]))
        fail(what + ": row " + std::to_string(r) + " has lower bound > upper bound (or NaN)");
    TracedTerm t;
    t.lower = out.rows.lower;
    t.upper = out.rows.upper;
    try {
      if (out.has_cost || rows > 0)
        t.node_block = nlp_->add_block(term.family(), stack({&x, &u, &p}), st.params,
                                       out.has_cost ? &out.cost : nullptr, out.rows.g);
      if (out.has_running_cost && with_controls) {
        const IntervalSymbols s = interval_symbols(x, u, p);
        const Expr q = quadrature(out.running_cost, s);
        t.running_block = nlp_->add_block(term.family(), s.z(), st.params, &q, VectorX(0));
      }
    } catch (const std::invalid_argument& e) {
      fail(what + ": " + e.what());
    }
    return t;
  }

  void place_term(const ocp::Term& term) {
    const int N = L_.intervals;
    const std::string what = "term '" + term.family() + "' (" + term.placement().str() + ")";
    std::vector<int> nodes = term.placement().resolve(N, pb_.schedule());
    if (term.needs_controls()) std::erase(nodes, N);
    const int nsp = term.n_stage_params();
    if (nsp < 0) fail(what + ": negative number of stage parameters");
    boxes_.emplace_back(&term, nodes);
    std::optional<TracedTerm> inner, last;  // nodes with controls; the final node
    for (const int k : nodes) {
      std::optional<TracedTerm>& t = k < N ? inner : last;
      if (!t) t = trace(term, k < N, what);
      if (t->node_block < 0 && t->running_block < 0) continue;
      std::vector<double> params(static_cast<std::size_t>(nsp), 0.0);
      if (nsp > 0) term.stage_params(k, params);
      if (t->node_block >= 0) {
        std::vector<int> vars;
        for (int i = 0; i < L_.nx; ++i) vars.push_back(L_.x(k) + i);
        if (k < N)
          for (int i = 0; i < L_.nu; ++i) vars.push_back(L_.u(k) + i);
        for (int i = 0; i < L_.np; ++i) vars.push_back(L_.p() + i);
        nlp_->add_instance(t->node_block, std::move(vars), params, t->lower, t->upper);
      }
      if (t->running_block >= 0) nlp_->add_instance(t->running_block, interval_vars(k), params);
    }
  }

  void apply_term_boxes() {
    const int N = L_.intervals;
    const auto& xs = pb_.states();
    const auto& us = pb_.controls();
    const auto& ps = pb_.parameters();
    for (const auto& [term, nodes] : boxes_) {
      for (const ocp::Box& box : term->boxes()) {
        const std::string what = "term '" + term->family() + "': box on '" + box.variable + "'";
        if (std::isnan(box.lower) || std::isnan(box.upper) || box.lower > box.upper)
          fail(what + " has lower bound " + std::to_string(box.lower) + " > upper bound " +
               std::to_string(box.upper));
        auto bound = [&](int v) {
          lb_[static_cast<std::size_t>(v)] = box.lower;
          ub_[static_cast<std::size_t>(v)] = box.upper;
        };
        if (const auto ix = box_targets(xs, box.variable); !ix.empty()) {
          for (const int k : nodes)
            for (const int i : ix) bound(L_.x(k) + i);
        } else if (const auto iu = box_targets(us, box.variable); !iu.empty()) {
          for (const int k : nodes)
            if (k < N)
              for (const int i : iu) bound(L_.u(k) + i);
        } else if (box.variable == "dt") {
          if (!L_.dt_control)
            fail(what + ": dt is a decision variable only when the horizon is per_interval");
          for (const int k : nodes)
            if (k < N) bound(L_.dt(k));
        } else if (const auto ip = box_targets(ps, box.variable); !ip.empty()) {
          for (const int i : ip) bound(L_.p() + i);
        } else {
          fail(what + ": unknown variable; states: " + list_names(xs.names()) +
               "; controls: " + list_names(us.names()) + "; parameters: " + list_names(ps.names()) +
               (L_.dt_control ? "; and dt" : ""));
        }
      }
    }
  }

  const ocp::Problem& pb_;
  const ocp::Model& model_;
  ocp::Horizon hz_;
  CollocationMethod method_;
  RadauScheme scheme_;
  std::vector<double> inner_tau_;
  CollocationLayout L_;
  int T_index_ = -1;
  int nlp_rows_of_block_ = 0;
  std::unique_ptr<nlp::StagedProblem> nlp_;
  std::vector<double> lb_, ub_, guess_;
  std::vector<std::pair<const ocp::Term*, std::vector<int>>> boxes_;
};

}  // namespace

DirectCollocation::DirectCollocation(CollocationMethod method, int degree)
    : method_(method), degree_(degree) {
  if (method == CollocationMethod::radau && (degree < 1 || degree > 5))
    fail("the radau degree must be in 1..5, not " + std::to_string(degree));
}

std::unique_ptr<ocp::Discretization> DirectCollocation::transcribe(
    const ocp::Problem& problem, std::shared_ptr<const ocp::Integrator> /*integrator*/) const {
  try {
    problem.validate();
  } catch (const std::exception& e) {
    fail(std::string("invalid problem: ") + e.what());
  }
  return Builder(problem, method_, degree_).build();
}

CollocationDiscretization::CollocationDiscretization(std::unique_ptr<nlp::StagedProblem> nlp,
                                                     CollocationLayout layout,
                                                     std::vector<double> inner_tau,
                                                     ocp::Horizon horizon, int T_index,
                                                     std::vector<std::string> state_names,
                                                     std::vector<std::string> control_names,
                                                     std::vector<std::string> parameter_names)
    : nlp_(std::move(nlp)),
      layout_(layout),
      inner_tau_(std::move(inner_tau)),
      horizon_(horizon),
      T_index_(T_index),
      state_names_(std::move(state_names)),
      control_names_(std::move(control_names)),
      parameter_names_(std::move(parameter_names)) {}

void CollocationDiscretization::check_size(std::span<const double> z) const {
  if (static_cast<int>(z.size()) != layout_.n_var())
    fail("the decision vector has " + std::to_string(z.size()) + " entries, expected " +
         std::to_string(layout_.n_var()));
}

std::vector<double> CollocationDiscretization::node_times(std::span<const double> z) const {
  const int N = layout_.intervals;
  std::vector<double> t(static_cast<std::size_t>(N) + 1, 0.0);
  if (layout_.dt_control) {
    for (int k = 0; k < N; ++k)
      t[static_cast<std::size_t>(k) + 1] = t[static_cast<std::size_t>(k)] + z[layout_.dt(k)];
  } else {
    const double T = horizon_.mode == ocp::TimeMode::free ? z[layout_.p() + T_index_] : horizon_.T;
    for (int k = 0; k <= N; ++k) t[static_cast<std::size_t>(k)] = T * k / N;
  }
  return t;
}

ocp::Trajectories CollocationDiscretization::trajectories(std::span<const double> z) const {
  check_size(z);
  const auto& L = layout_;
  const int N = L.intervals;
  ocp::Trajectories t;
  t.state_names = state_names_;
  t.control_names = control_names_;
  t.parameter_names = parameter_names_;
  t.time = node_times(z);
  t.x.resize(L.nx, N + 1);
  t.u.resize(L.nu, N);
  t.p.resize(L.np);
  for (int k = 0; k <= N; ++k) {
    for (int i = 0; i < L.nx; ++i) t.x(i, k) = z[L.x(k) + i];
    if (k < N)
      for (int i = 0; i < L.nu; ++i) t.u(i, k) = z[L.u(k) + i];
  }
  for (int i = 0; i < L.np; ++i) t.p[i] = z[L.p() + i];
  return t;
}

CollocationPoints CollocationDiscretization::points(std::span<const double> z) const {
  check_size(z);
  const auto& L = layout_;
  const int N = L.intervals;
  const std::vector<double> tn = node_times(z);
  const int n = N * (L.n_inner + 1) + 1;
  CollocationPoints out;
  out.x.resize(L.nx, n);
  int col = 0;
  auto add = [&](double time, int first, int interval, bool node) {
    out.time.push_back(time);
    out.interval.push_back(interval);
    out.node.push_back(node);
    for (int i = 0; i < L.nx; ++i) out.x(i, col) = z[first + i];
    ++col;
  };
  for (int k = 0; k <= N; ++k) {
    const auto uk = static_cast<std::size_t>(k);
    add(tn[uk], L.x(k), k, true);
    if (k == N) break;
    for (int j = 0; j < L.n_inner; ++j)
      add(tn[uk] + inner_tau_[static_cast<std::size_t>(j)] * (tn[uk + 1] - tn[uk]), L.inner(k, j),
          k, false);
  }
  return out;
}

}  // namespace belay::transcriptions
