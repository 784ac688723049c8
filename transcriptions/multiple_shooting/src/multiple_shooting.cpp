#include "belay/transcriptions/multiple_shooting.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "step_block.hpp"

namespace belay::transcriptions {

namespace {

using ocp::TimeMode;
using sym::Expr;
using sym::VectorX;

[[noreturn]] void fail(const std::string& why) {
  throw std::invalid_argument("multiple_shooting: " + why);
}

VectorX concat(std::initializer_list<const VectorX*> parts) {
  Eigen::Index n = 0;
  for (const VectorX* v : parts) n += v->size();
  VectorX out(n);
  Eigen::Index i = 0;
  for (const VectorX* v : parts)
    for (Eigen::Index j = 0; j < v->size(); ++j) out[i++] = (*v)[j];
  return out;
}

void append_range(std::vector<int>& vars, int first, int n) {
  for (int i = 0; i < n; ++i) vars.push_back(first + i);
}

std::string join(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? std::string("(none)") : s;
}

// Indices of a component, or of every entry of a vector base name; empty if unknown.
std::vector<int> find_all(const ocp::VariableSet& set, const std::string& name) {
  if (int i = set.find(name); i >= 0) return {i};
  if (set.find(name + "[0]") >= 0) return set.indices(name);
  return {};
}

// Builds the NLP of one problem.
class Builder {
 public:
  Builder(const ocp::Problem& problem, const ocp::Integrator& integrator)
      : problem_(problem),
        model_(problem.model()),
        integrator_(integrator),
        horizon_(problem.horizon()) {
    L_.intervals = horizon_.intervals;
    L_.nx = problem.states().size();
    L_.nu_model = problem.controls().size();
    L_.dt_control = horizon_.mode == TimeMode::per_interval;
    L_.nu = L_.nu_model + (L_.dt_control ? 1 : 0);
    L_.np = problem.parameters().size();
    if (L_.nx < 1) fail("the model '" + model_.name() + "' has no states");
    if (horizon_.mode == TimeMode::free) {
      T_index_ = problem.parameters().find("T");
      if (T_index_ < 0)
        fail("the horizon is free but the problem has no parameter 'T' (call set_horizon)");
    }
    if (L_.dt_control && problem.controls().find("dt") >= 0)
      fail("the model has a control named 'dt', which clashes with the per-interval time step");
    nlp_ = std::make_unique<nlp::StagedProblem>(L_.n_var());
  }

  std::unique_ptr<MultipleShootingDiscretization> build() {
    variables();
    continuity();
    if (horizon_.dt_per_action) dt_per_action();
    for (const auto& term : problem_.terms()) add_term(*term);
    apply_boxes();
    clip_guess();
    nlp_->finalize();
    std::vector<std::string> controls = problem_.controls().names();
    if (L_.dt_control) controls.emplace_back("dt");
    return std::make_unique<MultipleShootingDiscretization>(
        std::move(nlp_), L_, horizon_, T_index_, problem_.states().names(), std::move(controls),
        problem_.parameters().names());
  }

 private:
  // dt of the interval as an expression of the local u (incl. dt) and p symbols.
  Expr dt_expr(const VectorX& u, const VectorX& p) const {
    const double N = horizon_.intervals;
    switch (horizon_.mode) {
      case TimeMode::fixed:
        return Expr(horizon_.T / N);
      case TimeMode::free:
        return p[T_index_] / N;
      case TimeMode::per_interval:
        return u[L_.nu_model];
    }
    return Expr(0.0);
  }

  // dt of the interval as an entry of a numeric step's input w, for a block whose z holds u (incl.
  // dt) from u_off and the problem parameters from p_off.
  detail::StepSource dt_source(int u_off, int p_off) const {
    using From = detail::StepSource::From;
    const double N = horizon_.intervals;
    switch (horizon_.mode) {
      case TimeMode::fixed:
        return {From::constant, 0, 1.0, horizon_.T / N};
      case TimeMode::free:
        return {From::z, p_off + T_index_, 1.0 / N, 0.0};
      case TimeMode::per_interval:
        return {From::z, u_off + L_.nu_model, 1.0, 0.0};
    }
    return {};
  }

  VectorX dynamics(const VectorX& x, const VectorX& u) const {
    VectorX f = model_.dynamics(x, u);
    if (f.size() != L_.nx)
      fail("the dynamics of model '" + model_.name() + "' have " + std::to_string(f.size()) +
           " entries for " + std::to_string(L_.nx) + " states");
    return f;
  }

  void variables() {
    const auto& xs = problem_.states();
    const auto& us = problem_.controls();
    const auto& ps = problem_.parameters();
    const auto& guess = problem_.guess();
    const int N = L_.intervals;
    for (int k = 0; k <= N; ++k) {
      for (int i = 0; i < L_.nx; ++i) {
        const int v = L_.x(k) + i;
        nlp_->set_bounds(v, xs[i].lower, xs[i].upper);
        nlp_->set_guess(v, guess.x.empty() ? xs[i].guess : guess.x[k][i]);
      }
      nlp_->add_variable_block({"x_" + std::to_string(k), L_.x(k), L_.nx});
      if (k == N) break;
      for (int i = 0; i < L_.nu_model; ++i) {
        const int v = L_.u(k) + i;
        nlp_->set_bounds(v, us[i].lower, us[i].upper);
        nlp_->set_guess(v, guess.u.empty() ? us[i].guess : guess.u[k][i]);
      }
      if (L_.dt_control) {
        nlp_->set_bounds(L_.dt(k), horizon_.dt_min, horizon_.dt_max);
        nlp_->set_guess(L_.dt(k), horizon_.dt_guess);
      }
      if (L_.nu > 0) nlp_->add_variable_block({"u_" + std::to_string(k), L_.u(k), L_.nu});
    }
    for (int i = 0; i < L_.np; ++i) {
      nlp_->set_bounds(L_.p() + i, ps[i].lower, ps[i].upper);
      nlp_->set_guess(L_.p() + i, ps[i].guess);
    }
    if (L_.np > 0) nlp_->add_variable_block({"p", L_.p(), L_.np});
    // Kept to apply the boxes and clip the guess (StagedProblem has no getters before finalize).
    lb_.resize(L_.n_var());
    ub_.resize(L_.n_var());
    x0_.resize(L_.n_var());
    nlp_->bounds(lb_, ub_, {}, {});
    nlp_->initial_guess(x0_);
  }

  // dt_{k+1} - dt_k = 0 for consecutive intervals of one schedule span.
  void dt_per_action() {
    if (!L_.dt_control) fail("dt_per_action needs a per_interval horizon");
    if (problem_.schedule().empty()) fail("dt_per_action needs a schedule");
    const VectorX z = sym::symbols("dt", 2);
    VectorX g(1);
    g[0] = z[1] - z[0];
    const int block = nlp_->add_block("dt_per_action", z, VectorX(0), nullptr, g);
    for (const auto& span : problem_.schedule().spans())
      for (int k = span.first_interval; k + 1 < span.first_interval + span.n_intervals; ++k)
        nlp_->add_instance(block, {L_.dt(k), L_.dt(k + 1)}, {}, {0.0}, {0.0});
  }

  void continuity() {
    const VectorX x = sym::symbols("x", L_.nx), u = sym::symbols("u", L_.nu),
                  xn = sym::symbols("x_next", L_.nx), p = sym::symbols("p", L_.np);
    const VectorX um = u.head(L_.nu_model);
    const ocp::Ode f = [this](const VectorX& xa, const VectorX& ua) { return dynamics(xa, ua); };
    const std::optional<VectorX> own = model_.discrete_step(x, um, dt_expr(u, p));
    int block = -1;
    if (!own && integrator_.is_numeric()) {
      // z = [x, u, x_next, p]; g = F(x, u_model, dt) - x_next.
      detail::StepBlockSpec spec;
      spec.step = integrator_.step_function(f, L_.nx, L_.nu_model);
      spec.nz = 2 * L_.nx + L_.nu + L_.np;
      for (int i = 0; i < L_.nx; ++i) spec.sources.push_back({detail::StepSource::From::z, i});
      for (int i = 0; i < L_.nu_model; ++i)
        spec.sources.push_back({detail::StepSource::From::z, L_.nx + i});
      spec.sources.push_back(dt_source(L_.nx, 2 * L_.nx + L_.nu));
      for (int i = 0; i < L_.nx; ++i) spec.next.push_back(L_.nx + L_.nu + i);
      block = nlp_->add_block("continuity", detail::step_block("continuity", std::move(spec)));
    } else {
      const VectorX xe = own ? *own : integrator_.step(f, x, um, dt_expr(u, p));
      if (xe.size() != L_.nx)
        fail("integrator '" + integrator_.name() + "' returned " + std::to_string(xe.size()) +
             " states for " + std::to_string(L_.nx));
      const VectorX g = xe - xn;
      const VectorX z = concat({&x, &u, &xn, &p});
      block = nlp_->add_block("continuity", z, VectorX(0), nullptr, g);
    }
    const std::vector<double> zeros(L_.nx, 0.0);
    for (int k = 0; k < L_.intervals; ++k) {
      std::vector<int> vars;
      append_range(vars, L_.x(k), L_.nx);
      append_range(vars, L_.u(k), L_.nu);
      append_range(vars, L_.x(k + 1), L_.nx);
      append_range(vars, L_.p(), L_.np);
      nlp_->add_instance(block, std::move(vars), {}, zeros, zeros);
    }
  }

  struct Variant {
    int block = -1;          // cost and/or rows, -1 if none
    int running_block = -1;  // integrated running cost, -1 if none
    std::vector<double> lower, upper;
  };

  Variant trace(const ocp::Term& term, bool with_controls, const std::string& what) {
    ocp::Stage stage;
    stage.model = &model_;
    stage.states = &problem_.states();
    stage.controls = &problem_.controls();
    stage.parameters = &problem_.parameters();
    const VectorX x = sym::symbols("x", L_.nx);
    const VectorX u = with_controls ? sym::symbols("u", L_.nu) : VectorX(0);
    const VectorX p = sym::symbols("p", L_.np);
    stage.x = x;
    stage.p = p;
    stage.params = sym::symbols("s", term.n_stage_params());
    if (with_controls) {
      stage.u = u.head(L_.nu_model);
      stage.dt = dt_expr(u, p);
    } else {
      stage.dt = Expr(0.0);
    }
    ocp::TermOutput out;
    try {
      out = term.build(stage);
    } catch (const std::exception& e) {
      fail(what + ": " + e.what());
    }
    Variant v;
    const auto ng = static_cast<std::size_t>(out.rows.g.size());
    if (out.rows.lower.size() != ng || out.rows.upper.size() != ng)
      fail(what + ": " + std::to_string(ng) + " rows with " +
           std::to_string(out.rows.lower.size()) + " lower and " +
           std::to_string(out.rows.upper.size()) + " upper bounds");
    for (std::size_t r = 0; r < ng; ++r)
      if (!(out.rows.lower[r] <= out.rows.upper[r]))
        fail(what + ": row " + std::to_string(r) + " has lower bound > upper bound (or NaN)");
    v.lower = out.rows.lower;
    v.upper = out.rows.upper;
    const VectorX z = concat({&x, &u, &p});
    try {
      if (out.has_cost || ng > 0)
        v.block = nlp_->add_block(term.family(), z, stage.params,
                                  out.has_cost ? &out.cost : nullptr, out.rows.g);
      if (out.has_running_cost && with_controls && integrator_.is_numeric()) {
        v.running_block = numeric_running_cost(term, out.running_cost, x, u, p, stage.params);
      } else if (out.has_running_cost && with_controls) {
        // Augmented ODE [x' = f(x, u); q' = L(x, u)], L re-expressed on the integrator's stage
        // states.
        const Expr L = out.running_cost;
        std::vector<Expr> from, to_u;
        for (Eigen::Index i = 0; i < x.size(); ++i) from.push_back(x[i]);
        for (Eigen::Index i = 0; i < stage.u.size(); ++i) from.push_back(stage.u[i]);
        const int nx = L_.nx;
        const ocp::Ode aug = [&, nx](const VectorX& xa, const VectorX& ua) {
          const VectorX xs = xa.head(nx);
          const VectorX f = dynamics(xs, ua);
          std::vector<Expr> to;
          for (Eigen::Index i = 0; i < xs.size(); ++i) to.push_back(xs[i]);
          for (Eigen::Index i = 0; i < ua.size(); ++i) to.push_back(ua[i]);
          VectorX out_a(nx + 1);
          out_a.head(nx) = f;
          out_a[nx] = sym::substitute({L}, from, to)[0];
          return out_a;
        };
        VectorX xa0(nx + 1);
        xa0.head(nx) = x;
        xa0[nx] = Expr(0.0);
        const VectorX xa1 = integrator_.step(aug, xa0, stage.u, stage.dt);
        if (xa1.size() != nx + 1)
          fail(what + ": the integrator returned the wrong number of states");
        const Expr q = xa1[nx];
        v.running_block = nlp_->add_block(term.family(), z, stage.params, &q, VectorX(0));
      }
    } catch (const std::invalid_argument& e) {
      const std::string msg = e.what();
      if (msg.rfind("multiple_shooting:", 0) == 0) throw;
      fail(what + ": " + msg);
    }
    return v;
  }

  // A running cost L(x, u, p, s) through a numeric integrator: the step of the augmented ODE
  // [x' = f(x, u); q' = L] with controls [u, p, s] (all constant over the interval), q(t_k) = 0,
  // as a cost block over z = [x_k, u_k, p] with the term's stage parameters s as block parameters.
  int numeric_running_cost(const ocp::Term& term, const Expr& L, const VectorX& x, const VectorX& u,
                           const VectorX& p, const VectorX& s) {
    const int nx = L_.nx, nu = L_.nu, np = L_.np, ns = static_cast<int>(s.size());
    std::vector<Expr> from;
    for (const VectorX* v : {&x, &u, &p, &s})
      for (Eigen::Index i = 0; i < v->size(); ++i) from.push_back((*v)[i]);
    const ocp::Ode aug = [&](const VectorX& xa, const VectorX& ua) {
      const VectorX xs = xa.head(nx);
      std::vector<Expr> to;
      for (Eigen::Index i = 0; i < xs.size(); ++i) to.push_back(xs[i]);
      for (Eigen::Index i = 0; i < ua.size(); ++i) to.push_back(ua[i]);
      VectorX out_a(nx + 1);
      out_a.head(nx) = dynamics(xs, ua.head(L_.nu_model));
      out_a[nx] = sym::substitute({L}, from, to)[0];
      return out_a;
    };
    using From = detail::StepSource::From;
    detail::StepBlockSpec spec;
    spec.step = integrator_.step_function(aug, nx + 1, nu + np + ns);
    spec.nz = nx + nu + np;
    spec.np = ns;
    for (int i = 0; i < nx; ++i) spec.sources.push_back({From::z, i});
    spec.sources.push_back({From::constant, 0});  // q(t_k) = 0
    for (int i = 0; i < nu + np; ++i) spec.sources.push_back({From::z, nx + i});
    for (int i = 0; i < ns; ++i) spec.sources.push_back({From::p, i});
    spec.sources.push_back(dt_source(nx, nx + nu));
    spec.row = nx;
    return nlp_->add_block(term.family(),
                           detail::step_block(term.family() + "_running", std::move(spec)));
  }

  void add_term(const ocp::Term& term) {
    const int N = L_.intervals;
    const std::string what = "term '" + term.family() + "' (" + term.placement().str() + ")";
    std::vector<int> nodes = term.placement().resolve(N, problem_.schedule());
    if (term.needs_controls()) std::erase(nodes, N);
    const int nsp = term.n_stage_params();
    if (nsp < 0) fail(what + ": negative number of stage parameters");
    boxes_.push_back({&term, nodes});
    bool traced[2] = {false, false};
    Variant variants[2];
    for (int k : nodes) {
      const bool with_controls = k < N;
      Variant& v = variants[with_controls ? 1 : 0];
      if (!traced[with_controls ? 1 : 0]) {
        v = trace(term, with_controls, what);
        traced[with_controls ? 1 : 0] = true;
      }
      if (v.block < 0 && v.running_block < 0) continue;
      std::vector<double> params(static_cast<std::size_t>(nsp), 0.0);
      if (nsp > 0) term.stage_params(k, params);
      std::vector<int> vars;
      append_range(vars, L_.x(k), L_.nx);
      if (with_controls) append_range(vars, L_.u(k), L_.nu);
      append_range(vars, L_.p(), L_.np);
      if (v.block >= 0) nlp_->add_instance(v.block, vars, params, v.lower, v.upper);
      if (v.running_block >= 0) nlp_->add_instance(v.running_block, vars, params);
    }
  }

  void apply_boxes() {
    const int N = L_.intervals;
    const auto& xs = problem_.states();
    const auto& us = problem_.controls();
    const auto& ps = problem_.parameters();
    for (const auto& [term, nodes] : boxes_) {
      for (const ocp::Box& box : term->boxes()) {
        const std::string what = "term '" + term->family() + "': box on '" + box.variable + "'";
        if (std::isnan(box.lower) || std::isnan(box.upper) || box.lower > box.upper)
          fail(what + " has lower bound " + std::to_string(box.lower) + " > upper bound " +
               std::to_string(box.upper));
        auto set = [&](int v) {
          lb_[v] = box.lower;
          ub_[v] = box.upper;
        };
        if (auto idx = find_all(xs, box.variable); !idx.empty()) {
          for (int k : nodes)
            for (int i : idx) set(L_.x(k) + i);
        } else if (idx = find_all(us, box.variable); !idx.empty()) {
          for (int k : nodes)
            if (k < N)
              for (int i : idx) set(L_.u(k) + i);
        } else if (box.variable == "dt") {
          if (!L_.dt_control)
            fail(what + ": dt is a decision variable only when the horizon is per_interval");
          for (int k : nodes)
            if (k < N) set(L_.dt(k));
        } else if (idx = find_all(ps, box.variable); !idx.empty()) {
          for (int i : idx) set(L_.p() + i);
        } else {
          fail(what + ": unknown variable; states: " + join(xs.names()) +
               "; controls: " + join(us.names()) + "; parameters: " + join(ps.names()) +
               (L_.dt_control ? "; and dt" : ""));
        }
      }
    }
    for (int v = 0; v < L_.n_var(); ++v) nlp_->set_bounds(v, lb_[v], ub_[v]);
  }

  void clip_guess() {
    for (int v = 0; v < L_.n_var(); ++v) {
      const double g = std::clamp(x0_[v], lb_[v], ub_[v]);
      if (g != x0_[v]) nlp_->set_guess(v, g);
    }
  }

  const ocp::Problem& problem_;
  const ocp::Model& model_;
  const ocp::Integrator& integrator_;
  ocp::Horizon horizon_;
  MultipleShootingLayout L_;
  int T_index_ = -1;
  std::unique_ptr<nlp::StagedProblem> nlp_;
  std::vector<double> lb_, ub_, x0_;
  std::vector<std::pair<const ocp::Term*, std::vector<int>>> boxes_;
};

}  // namespace

MultipleShootingDiscretization::MultipleShootingDiscretization(
    std::unique_ptr<nlp::StagedProblem> nlp, MultipleShootingLayout layout, ocp::Horizon horizon,
    int T_index, std::vector<std::string> state_names, std::vector<std::string> control_names,
    std::vector<std::string> parameter_names)
    : nlp_(std::move(nlp)),
      layout_(layout),
      horizon_(horizon),
      T_index_(T_index),
      state_names_(std::move(state_names)),
      control_names_(std::move(control_names)),
      parameter_names_(std::move(parameter_names)) {}

ocp::Trajectories MultipleShootingDiscretization::trajectories(std::span<const double> z) const {
  const auto& L = layout_;
  if (static_cast<int>(z.size()) != L.n_var())
    fail("trajectories: the decision vector has " + std::to_string(z.size()) +
         " entries, expected " + std::to_string(L.n_var()));
  const int N = L.intervals;
  ocp::Trajectories t;
  t.state_names = state_names_;
  t.control_names = control_names_;
  t.parameter_names = parameter_names_;
  t.x.resize(L.nx, N + 1);
  t.u.resize(L.nu, N);
  t.p.resize(L.np);
  for (int k = 0; k <= N; ++k)
    for (int i = 0; i < L.nx; ++i) t.x(i, k) = z[L.x(k) + i];
  for (int k = 0; k < N; ++k)
    for (int i = 0; i < L.nu; ++i) t.u(i, k) = z[L.u(k) + i];
  for (int i = 0; i < L.np; ++i) t.p[i] = z[L.p() + i];
  t.time.resize(static_cast<std::size_t>(N) + 1);
  if (L.dt_control) {
    double s = 0;
    t.time[0] = 0;
    for (int k = 0; k < N; ++k) t.time[k + 1] = s += z[L.dt(k)];
  } else {
    const double T = horizon_.mode == ocp::TimeMode::free ? z[L.p() + T_index_] : horizon_.T;
    for (int k = 0; k <= N; ++k) t.time[k] = T * k / N;
  }
  return t;
}

std::unique_ptr<ocp::Discretization> MultipleShooting::transcribe(
    const ocp::Problem& problem, std::shared_ptr<const ocp::Integrator> integrator) const {
  try {
    problem.validate();
  } catch (const std::exception& e) {
    fail(std::string("invalid problem: ") + e.what());
  }
  if (!integrator) fail("needs an integrator (e.g. rk4)");
  Builder builder(problem, *integrator);
  return builder.build();
}

}  // namespace belay::transcriptions
