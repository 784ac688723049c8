#include "belay/transcriptions/multiple_shooting.hpp"

#include <stdexcept>
#include <string>
#include <utility>

#include "step_block.hpp"

namespace belay::transcriptions {

namespace {

using ocp::TimeMode;
using sym::Expr;
using sym::VectorX;

VectorX concat(std::initializer_list<const VectorX*> parts) {
  Eigen::Index n = 0;
  for (const VectorX* v : parts) n += v->size();
  VectorX out(n);
  Eigen::Index i = 0;
  for (const VectorX* v : parts)
    for (Eigen::Index j = 0; j < v->size(); ++j) out[i++] = (*v)[j];
  return out;
}

// The NLP of one problem: the kit, with continuity rows and running costs by the integrator.
class Builder final : public Kit {
 public:
  // The problem is checked first (by the kit), then the integrator.
  Builder(const ocp::Problem& problem, const ocp::Integrator* integrator)
      : Kit("multiple_shooting", problem, {}), integrator_(*checked(integrator)) {}

 protected:
  bool explicit_dynamics() const override { return true; }
  bool honours_discrete_step() const override { return true; }

  // g = step(f, x_k, u_k, dt_k) - x_{k+1} over z = [x_k, u_k, x_{k+1}, p].
  void add_interval_rows() override {
    const NodeLayout& L = layout();
    const VectorX x = sym::symbols("x", L.nx), u = sym::symbols("u", L.nu),
                  xn = sym::symbols("x_next", L.nx), p = sym::symbols("p", L.np);
    const VectorX um = u.head(L.nu_model);
    const ocp::Ode f = [this](const VectorX& xa, const VectorX& ua) { return dynamics(xa, ua); };
    const std::optional<VectorX> own = model().discrete_step(x, um, interval_length(u, p));
    if (own.has_value() != model().has_discrete_step())
      fail("the model '" + model().name() + "' says it " +
           (own ? "has no discrete step, but discrete_step() returned one"
                : "has a discrete step, but discrete_step() returned none"));
    int block = -1;
    if (!own && integrator_.is_numeric()) {
      // z = [x, u, x_next, p]; g = F(x, u_model, dt) - x_next.
      detail::StepBlockSpec spec;
      spec.step = integrator_.step_function(f, L.nx, L.nu_model);
      spec.nz = 2 * L.nx + L.nu + L.np;
      for (int i = 0; i < L.nx; ++i) spec.sources.push_back({detail::StepSource::From::z, i});
      for (int i = 0; i < L.nu_model; ++i)
        spec.sources.push_back({detail::StepSource::From::z, L.nx + i});
      spec.sources.push_back(dt_source(L.nx, 2 * L.nx + L.nu));
      for (int i = 0; i < L.nx; ++i) spec.next.push_back(L.nx + L.nu + i);
      block = nlp().add_block("continuity", detail::step_block("continuity", std::move(spec)));
    } else {
      const VectorX xe = own ? *own : integrator_.step(f, x, um, interval_length(u, p));
      if (xe.size() != L.nx)
        fail("integrator '" + integrator_.name() + "' returned " + std::to_string(xe.size()) +
             " states for " + std::to_string(L.nx));
      const VectorX g = xe - xn;
      block = nlp().add_block("continuity", concat({&x, &u, &xn, &p}), VectorX(0), nullptr, g);
    }
    add_interval_instances(block, L.nx);
  }

  RunningCost add_running_cost(const ocp::Term& term, const TermSymbols& at,
                               const Expr& L) override {
    if (integrator_.is_numeric())
      return {numeric_running_cost(term, L, at.x, at.u, at.p, at.s), false};
    return {symbolic_running_cost(at, L), false};
  }

 private:
  const ocp::Integrator* checked(const ocp::Integrator* integrator) const {
    if (!integrator) fail("needs an integrator (e.g. rk4)");
    return integrator;
  }

  // dt of the interval as an entry of a numeric step's input w, for a block whose z holds u (incl.
  // dt) from u_off and the problem parameters from p_off.
  detail::StepSource dt_source(int u_off, int p_off) const {
    using From = detail::StepSource::From;
    const double N = horizon().intervals;
    switch (horizon().mode) {
      case TimeMode::fixed:
        return {From::constant, 0, 1.0, horizon().T / N};
      case TimeMode::free:
        return {From::z, p_off + T_index(), 1.0 / N, 0.0};
      case TimeMode::per_interval:
        return {From::z, u_off + layout().nu_model, 1.0, 0.0};
    }
    return {};
  }

  // The augmented ODE [x' = f(x, u); q' = L(x, u)] stepped by the integrator from q(t_k) = 0, L
  // re-expressed on the integrator's stage states; a cost block q over z = [x_k, u_k, p].
  int symbolic_running_cost(const TermSymbols& at, const Expr& L) {
    const ocp::Stage& stage = at.stage;
    std::vector<Expr> from;
    for (Eigen::Index i = 0; i < at.x.size(); ++i) from.push_back(at.x[i]);
    for (Eigen::Index i = 0; i < stage.u.size(); ++i) from.push_back(stage.u[i]);
    const int nx = layout().nx;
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
    xa0.head(nx) = at.x;
    xa0[nx] = Expr(0.0);
    const VectorX xa1 = integrator_.step(aug, xa0, stage.u, stage.dt);
    if (xa1.size() != nx + 1)
      throw std::invalid_argument("the integrator returned the wrong number of states");
    const Expr q = xa1[nx];
    return nlp().add_block(at.family, at.z(), stage.params, &q, VectorX(0));
  }

  // A running cost L(x, u, p, s) through a numeric integrator: the step of the augmented ODE
  // [x' = f(x, u); q' = L] with controls [u, p, s] (all constant over the interval), q(t_k) = 0,
  // as a cost block over z = [x_k, u_k, p] with the term's stage parameters s as block parameters.
  int numeric_running_cost(const ocp::Term& term, const Expr& L, const VectorX& x, const VectorX& u,
                           const VectorX& p, const VectorX& s) {
    const int nx = layout().nx, nu = layout().nu, np = layout().np, ns = static_cast<int>(s.size());
    std::vector<Expr> from;
    for (const VectorX* v : {&x, &u, &p, &s})
      for (Eigen::Index i = 0; i < v->size(); ++i) from.push_back((*v)[i]);
    const ocp::Ode aug = [&](const VectorX& xa, const VectorX& ua) {
      const VectorX xs = xa.head(nx);
      std::vector<Expr> to;
      for (Eigen::Index i = 0; i < xs.size(); ++i) to.push_back(xs[i]);
      for (Eigen::Index i = 0; i < ua.size(); ++i) to.push_back(ua[i]);
      VectorX out_a(nx + 1);
      out_a.head(nx) = dynamics(xs, ua.head(layout().nu_model));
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
    return nlp().add_block(term.family(),
                           detail::step_block(term.family() + "_running", std::move(spec)));
  }

  const ocp::Integrator& integrator_;
};

}  // namespace

std::unique_ptr<ocp::Discretization> MultipleShooting::transcribe(
    const ocp::Problem& problem, std::shared_ptr<const ocp::Integrator> integrator) const {
  return Builder(problem, integrator.get()).build();
}

}  // namespace belay::transcriptions
