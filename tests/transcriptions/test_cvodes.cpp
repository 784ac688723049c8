// Tests of the numeric integrator path: numeric sym::Functions, StagedProblem blocks given as
// Functions, the CVODES step and its sensitivities (against RK4 with fine substeps and against
// finite differences), multiple shooting with CVODES (NLP derivatives, the limited-memory
// option), the "cvodes" plugin's options, and B2 / B4 solved with CVODES from their configs.
#include <belay/config.hpp>
#include <belay/plugin.hpp>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

#include "belay/integrators/cvodes.hpp"
#include "belay/integrators/rk4.hpp"
#include "belay/models/classic.hpp"
#include "belay/nlp/derivative_check.hpp"
#include "belay/nlp/staged.hpp"
#include "belay/run/setup.hpp"
#include "belay/transcriptions/multiple_shooting.hpp"
#include "test_helpers.hpp"

using namespace belay;
using namespace belay::test;
using Catch::Matchers::Contains;
using integrators::Cvodes;
using integrators::CvodesOptions;
using sym::Function;

namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

// y = [x0 x1, sin(x0)], with its Jacobian as a symbolic Function: a minimal numeric Function.
class Toy final : public sym::NumericFunction {
 public:
  void eval(const double* const* in, double* const* out, double*) const noexcept override {
    const double x0 = in[0] ? in[0][0] : 0.0, x1 = in[0] ? in[0][1] : 0.0;
    if (out[0]) {
      out[0][0] = x0 * x1;
      out[0][1] = std::sin(x0);
    }
  }
  Function jacobian(int, int) const override {
    const VectorX x = sym::symbols("x", 2);
    return Function("toy", {{"x", x}}, {{"y", vec({x[0] * x[1], sym::sin(x[0])})}}).jacobian(0, 0);
  }
  bool has_hessian() const override { return false; }
  Function lagrangian_hessian(const std::vector<int>&, int, int) const override {
    throw std::logic_error("unreachable");
  }
};

Function toy() {
  return Function("toy", {{"x", sym::Sparsity::dense(2, 1)}}, {{"y", sym::Sparsity::dense(2, 1)}},
                  std::make_shared<Toy>());
}

// max |a - b| / max(1, |b|) over the entries.
double rel_diff(const std::vector<double>& a, const std::vector<double>& b) {
  REQUIRE(a.size() == b.size());
  double e = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    e = std::max(e, std::abs(a[i] - b[i]) / std::max(1.0, std::abs(b[i])));
  return e;
}

// A step Function's value, Jacobians (dense nx x nw, column-major) and Lagrangian Hessian (dense
// nw x nw from the lower triangle) at (x, u, h) with multipliers lambda.
struct StepEval {
  std::vector<double> xf, jac, hess;
};
StepEval evaluate(const Function& F, const std::vector<double>& x, const std::vector<double>& u,
                  double h, const std::vector<double>& lambda, bool with_hessian = true) {
  StepEval r;
  const std::vector<std::vector<double>> in{x, u, {h}};
  r.xf = F(in)[0];
  for (int i = 0; i < 3; ++i) {
    const Function J = F.jacobian(0, i);
    const auto v = J(in)[0];
    const auto rows = J.sparsity_out(0).row_of_nz(), cols = J.sparsity_out(0).col_of_nz();
    std::vector<double> dense(static_cast<std::size_t>(J.sparsity_out(0).numel()), 0.0);
    for (std::size_t k = 0; k < v.size(); ++k)
      dense[static_cast<std::size_t>(cols[k] * J.sparsity_out(0).rows() + rows[k])] = v[k];
    r.jac.insert(r.jac.end(), dense.begin(), dense.end());
  }
  if (!with_hessian) return r;
  const Function H = F.lagrangian_hessian({0, 1, 2}, -1, 0);
  const int n = H.sparsity_out(0).rows();
  const auto v = H({x, u, {h}, lambda})[0];
  const auto rows = H.sparsity_out(0).row_of_nz(), cols = H.sparsity_out(0).col_of_nz();
  r.hess.assign(static_cast<std::size_t>(n * n), 0.0);
  for (std::size_t k = 0; k < v.size(); ++k) {
    r.hess[static_cast<std::size_t>(cols[k] * n + rows[k])] = v[k];
    r.hess[static_cast<std::size_t>(rows[k] * n + cols[k])] = v[k];
  }
  return r;
}

// RK4 with s and 2s substeps, Richardson-extrapolated ((16 R_2s - R_s) / 15, error O(h^6)): a
// fine reference at a fraction of the cost of building RK4 with many more substeps.
StepEval rk4_reference(const ocp::Ode& f, int nx, int nu, int s, const std::vector<double>& x,
                       const std::vector<double>& u, double h, const std::vector<double>& lambda,
                       bool with_hessian = true) {
  const StepEval a = evaluate(integrators::Rk4(s).step_function(f, nx, nu), x, u, h, lambda,
                              with_hessian),
                 b = evaluate(integrators::Rk4(2 * s).step_function(f, nx, nu), x, u, h, lambda,
                              with_hessian);
  auto mix = [](const std::vector<double>& p, const std::vector<double>& q) {
    std::vector<double> r(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) r[i] = (16 * q[i] - p[i]) / 15;
    return r;
  };
  return {mix(a.xf, b.xf), mix(a.jac, b.jac), mix(a.hess, b.hess)};
}

ocp::Ode ode_of(const ocp::Model& m) {
  return [&m](const VectorX& x, const VectorX& u) { return m.dynamics(x, u); };
}

CvodesOptions tight() {
  CvodesOptions o;
  o.reltol = o.abstol = 1e-12;
  return o;
}

plugin::Registry build_tree_registry() {
  const auto o = plugin::SearchOptions::only({BELAY_TEST_PLUGIN_DIR});
  return plugin::Registry(o);
}

}  // namespace

TEST_CASE("numeric sym::Function: ports, evaluation, derivatives and refusals", "[cvodes][sym]") {
  const Function f = toy();
  CHECK(f.is_numeric());
  CHECK_FALSE(f.has_hessian());
  CHECK(f.n_in() == 1);
  CHECK(f.nnz_out(0) == 2);
  CHECK(f.index_out("y") == 0);
  const auto y = f({{0.5, 2.0}})[0];
  CHECK(y[0] == Approx(1.0));
  CHECK(y[1] == Approx(std::sin(0.5)));
  const Function J = f.jacobian("y", "x");
  CHECK(J.sparsity_out(0).nnz() == 3);  // d sin(x0) / d x1 is structurally zero
  CHECK(f.jac_sparsity(0, 0) == J.sparsity_out(0));
  CHECK_THAT(f.dump(), Contains("numeric"));
  CHECK_THROWS_AS(f.expr_out(0), std::logic_error);
  CHECK_THROWS_AS(f.expr_in(0), std::logic_error);
  CHECK_THROWS_AS(f.generate_c("f"), std::logic_error);
  CHECK_THROWS_AS(f.jit(), std::logic_error);
  CHECK_THROWS_AS(f.gradient(0, 0), std::logic_error);
  CHECK_THROWS_AS(f.call({sym::SparseExpr(sym::symbols("a", 2))}), std::logic_error);
  CHECK_THAT(message_of([&] { (void)f.lagrangian_hessian({0}, -1, 0); }),
             Contains("first derivatives only"));
  CHECK_THAT(message_of([&] { (void)f.expr_out(0); }), Contains("'toy'"));
  CHECK_THROWS_AS(Function("bad", {{"x", sym::Sparsity::dense(1, 1)}}, {}, nullptr),
                  std::invalid_argument);
  CHECK_THROWS_AS(Function("bad", {{"x", sym::Sparsity::lower(2)}}, {}, std::make_shared<Toy>()),
                  std::invalid_argument);
  // Symbolic Functions are unchanged.
  const VectorX x = sym::symbols("x", 1);
  CHECK_FALSE(Function("s", {{"x", x}}, {{"y", x}}).is_numeric());
  CHECK(Function("s", {{"x", x}}, {{"y", x}}).has_hessian());
}

TEST_CASE("StagedProblem: a block given as a Function equals the block from expressions",
          "[cvodes][nlp]") {
  const VectorX z = sym::symbols("z", 3), p = sym::symbols("p", 1);
  const Expr cost = z[0] * z[1] * p[0] + sym::sin(z[2]);
  const VectorX g = vec({z[0] * z[0] - z[2], sym::exp(z[1]) * z[0]});
  auto make = [&](bool as_function) {
    auto nlp = std::make_unique<nlp::StagedProblem>(4);
    int b = -1;
    if (as_function) {
      const Function f("stage", {{"z", z}, {"p", p}}, {{"cost", cost}, {"g", g}});
      b = nlp->add_block("stage", f);
    } else {
      b = nlp->add_block("stage", z, p, &cost, g);
    }
    nlp->add_instance(b, {0, 1, 2}, {2.0}, {0, 0}, {0, 0});
    nlp->add_instance(b, {3, 1, 0}, {-1.0}, {0, 0}, {1, 1});
    nlp->finalize();
    return nlp;
  };
  auto a = make(false), b = make(true);
  REQUIRE(b->has_hessian());
  REQUIRE(a->jacobian_pattern().nnz() == b->jacobian_pattern().nnz());
  REQUIRE(a->hessian_pattern().nnz() == b->hessian_pattern().nnz());
  const auto x = random_point(4, 7);
  const std::vector<double> lam{0.3, -0.7, 1.1, 0.4};
  double fa = 0, fb = 0;
  REQUIRE(a->eval_f(x, fa));
  REQUIRE(b->eval_f(x, fb));
  CHECK(fa == Approx(fb));
  std::vector<double> ga(4), gb(4), ja(a->jacobian_pattern().nnz()), jb(ja.size()),
      ha(a->hessian_pattern().nnz()), hb(ha.size()), da(4), db(4);
  REQUIRE(a->eval_g(x, ga));
  REQUIRE(b->eval_g(x, gb));
  REQUIRE(a->eval_grad_f(x, da));
  REQUIRE(b->eval_grad_f(x, db));
  REQUIRE(a->eval_jac_g(x, ja));
  REQUIRE(b->eval_jac_g(x, jb));
  REQUIRE(a->eval_hessian(x, 0.5, lam, ha));
  REQUIRE(b->eval_hessian(x, 0.5, lam, hb));
  CHECK(rel_diff(gb, ga) < 1e-15);
  CHECK(rel_diff(db, da) < 1e-15);
  CHECK(rel_diff(jb, ja) < 1e-15);
  CHECK(rel_diff(hb, ha) < 1e-15);

  SECTION("a numeric block without a Hessian makes a problem without one") {
    nlp::StagedProblem nlp(2);
    const Function t = toy();
    const VectorX zz = sym::symbols("z", 2), pp(0);
    // The toy's y is the block's g once wrapped with inputs (z, p).
    struct Wrapped final : sym::NumericFunction {
      Function inner = toy();
      void eval(const double* const* in, double* const* out, double* w) const noexcept override {
        inner.eval(in, out, w);
      }
      Function jacobian(int, int) const override {
        const VectorX x = sym::symbols("x", 2), q(0);
        return Function("toy", {{"z", x}, {"p", q}}, {{"g", vec({x[0] * x[1], sym::sin(x[0])})}})
            .jacobian(0, 0);
      }
      bool has_hessian() const override { return false; }
      Function lagrangian_hessian(const std::vector<int>&, int, int) const override {
        throw std::logic_error("unreachable");
      }
    };
    const Function blockf("toy_block",
                          {{"z", sym::Sparsity::dense(2, 1)}, {"p", sym::Sparsity::dense(0, 1)}},
                          {{"g", sym::Sparsity::dense(2, 1)}}, std::make_shared<Wrapped>());
    const int blk = nlp.add_block("toy", blockf);
    nlp.add_instance(blk, {0, 1}, {}, {0, 0}, {0, 0});
    nlp.finalize();
    CHECK_FALSE(nlp.has_hessian());
    CHECK(nlp.hessian_pattern().nnz() == 0);
    std::vector<double> h;
    CHECK_FALSE(nlp.eval_hessian(std::vector<double>{0.1, 0.2}, 1.0, std::vector<double>{1, 1}, h));
    const auto report = nlp::check_derivatives(nlp, std::vector<double>{0.3, -0.8});
    INFO(report.summary());
    CHECK(report.ok);
    CHECK(report.jacobian.checked);
    CHECK_FALSE(report.hessian.checked);
  }
  SECTION("ports that do not fit are refused") {
    nlp::StagedProblem nlp(3);
    CHECK_THAT(message_of([&] {
                 nlp.add_block("x", Function("f", {{"z", z}}, {{"g", g}}));
               }),
               Contains("two inputs"));
    CHECK_THAT(message_of([&] {
                 nlp.add_block("x", Function("f", {{"z", z}, {"p", p}}, {{"rows", g}}));
               }),
               Contains("unexpected output 'rows'"));
    CHECK_THAT(message_of([&] {
                 nlp.add_block("x", Function("f", {{"z", z}, {"p", p}}, {{"cost", g}}));
               }),
               Contains("1x1"));
  }
}

TEST_CASE("cvodes: the step and its sensitivities equal RK4 with fine substeps",
          "[cvodes][integrator]") {
  const Cvodes cv(tight());
  SECTION("B2 Van der Pol") {
    const models::VanDerPol vdp;
    const Function F = cv.step_function(ode_of(vdp), 2, 1);
    CHECK(F.is_numeric());
    CHECK(F.has_hessian());
    CHECK_FALSE(integrators::Rk4(2).step_function(ode_of(vdp), 2, 1).is_numeric());
    for (unsigned seed : {1u, 2u, 3u}) {
      const auto x = random_point(2, seed, -1.5, 1.5), u = random_point(1, seed + 10);
      const auto lambda = random_point(2, seed + 20);
      const double h = 0.5 * seed;  // B2's dt is 0.5
      const StepEval a = evaluate(F, x, u, h, lambda),
                     b = rk4_reference(ode_of(vdp), 2, 1, 20, x, u, h, lambda);
      INFO("seed " << seed);
      CHECK(rel_diff(a.xf, b.xf) < 1e-6);
      CHECK(rel_diff(a.jac, b.jac) < 1e-6);
      CHECK(rel_diff(a.hess, b.hess) < 1e-6);
    }
  }
  // The Hessian of RK4 with many substeps is slow to build symbolically: n = 1 for it, and
  // the value and Jacobian for n = 2.
  for (const auto& [n, substeps, with_hessian] :
       {std::tuple(2, 8, false), std::tuple(1, 10, true)}) {
    DYNAMIC_SECTION("B4 hanging chain, n = " << n) {
      const models::HangingChain chain({n, 0.1, 20.0, 0.2, 9.81});
      const int nx = chain.nx();
      const Function F = cv.step_function(ode_of(chain), nx, 3);
      const Eigen::VectorXd rest = chain.rest_state();
      for (unsigned seed : {1u, 2u}) {
        auto x = random_point(nx, seed, -0.05, 0.05);
        for (int i = 0; i < nx; ++i) x[static_cast<std::size_t>(i)] += rest[i];
        const auto u = random_point(3, seed + 10), lambda = random_point(nx, seed + 20);
        const double h = 0.04;  // B4's dt
        const StepEval a = evaluate(F, x, u, h, lambda, with_hessian),
                       b = rk4_reference(ode_of(chain), nx, 3, substeps, x, u, h, lambda,
                                         with_hessian);
        INFO("seed " << seed);
        CHECK(rel_diff(a.xf, b.xf) < 1e-6);
        CHECK(rel_diff(a.jac, b.jac) < 1e-6);
        if (with_hessian) CHECK(rel_diff(a.hess, b.hess) < 1e-6);
      }
    }
  }
  SECTION("Adams gives the same step") {
    CvodesOptions o = tight();
    o.method = CvodesOptions::Method::adams;
    const models::VanDerPol vdp;
    const StepEval a =
        evaluate(Cvodes(o).step_function(ode_of(vdp), 2, 1), {0.3, -0.4}, {0.2}, 0.5, {1.0, -0.5});
    const StepEval b =
        evaluate(cv.step_function(ode_of(vdp), 2, 1), {0.3, -0.4}, {0.2}, 0.5, {1.0, -0.5});
    CHECK(rel_diff(a.xf, b.xf) < 1e-8);
    CHECK(rel_diff(a.jac, b.jac) < 1e-8);
    CHECK(rel_diff(a.hess, b.hess) < 1e-8);
  }
}

TEST_CASE("cvodes: Jacobian and Hessian of the step equal finite differences",
          "[cvodes][integrator]") {
  const Cvodes cv(tight());
  const models::VanDerPol vdp;
  const models::HangingChain chain({1, 0.1, 20.0, 0.2, 9.81});
  struct Case {
    const ocp::Model* model;
    int nx, nu;
    double h;
  };
  for (const Case& c : {Case{&vdp, 2, 1, 0.5}, Case{&chain, chain.nx(), 3, 0.04}}) {
    const Function F = cv.step_function(ode_of(*c.model), c.nx, c.nu);
    const int nw = c.nx + c.nu + 1;
    for (unsigned seed : {4u, 5u}) {
      INFO(c.model->name() << ", seed " << seed);
      auto w = random_point(nw, seed, -0.5, 0.5);
      if (c.model == &chain) {
        const Eigen::VectorXd rest = chain.rest_state();
        for (int i = 0; i < c.nx; ++i) w[static_cast<std::size_t>(i)] = rest[i] + 0.1 * w[i];
      }
      w.back() = c.h * (1 + 0.2 * seed);
      const auto lambda = random_point(c.nx, seed + 30);
      auto split = [&](const std::vector<double>& v) {
        return std::tuple(std::vector<double>(v.begin(), v.begin() + c.nx),
                          std::vector<double>(v.begin() + c.nx, v.begin() + c.nx + c.nu), v.back());
      };
      auto [x, u, h] = split(w);
      const StepEval e = evaluate(F, x, u, h, lambda);
      const double step = 2e-5;  // central differences; CVODES's noise is ~1e-12 / step
      double jac_err = 0, hess_err = 0;
      for (int j = 0; j < nw; ++j) {
        auto wp = w, wm = w;
        wp[static_cast<std::size_t>(j)] += step;
        wm[static_cast<std::size_t>(j)] -= step;
        auto [xp, up, hp] = split(wp);
        auto [xm, um, hm] = split(wm);
        const StepEval ep = evaluate(F, xp, up, hp, lambda, false),
                       em = evaluate(F, xm, um, hm, lambda, false);
        for (int r = 0; r < c.nx; ++r) {
          const double fd = (ep.xf[r] - em.xf[r]) / (2 * step);
          const double ex = e.jac[static_cast<std::size_t>(j * c.nx + r)];
          jac_err = std::max(jac_err, std::abs(fd - ex) / std::max(1.0, std::abs(fd)));
        }
        // d/dw_j of lambda^T dF/dw_i is row j of the Hessian.
        for (int i = 0; i < nw; ++i) {
          double fd = 0;
          for (int r = 0; r < c.nx; ++r)
            fd += lambda[r] *
                  (ep.jac[static_cast<std::size_t>(i * c.nx + r)] -
                   em.jac[static_cast<std::size_t>(i * c.nx + r)]) /
                  (2 * step);
          const double ex = e.hess[static_cast<std::size_t>(i * nw + j)];
          hess_err = std::max(hess_err, std::abs(fd - ex) / std::max(1.0, std::abs(fd)));
        }
      }
      CHECK(jac_err < 1e-5);
      CHECK(hess_err < 1e-5);
    }
  }
}

TEST_CASE("cvodes: failures are NaN, options are checked, no symbolic step",
          "[cvodes][integrator]") {
  CvodesOptions o;
  o.max_steps = 3;
  const models::VanDerPol vdp;
  const Function F = Cvodes(o).step_function(ode_of(vdp), 2, 1);
  const auto xf = F({{1.0, 2.0}, {0.0}, {10.0}})[0];
  CHECK(std::isnan(xf[0]));
  const auto nan_in = F({{1.0, std::nan("")}, {0.0}, {0.5}})[0];
  CHECK(std::isnan(nan_in[1]));
  // h = 0 is the identity, negative h integrates backwards.
  const Cvodes cv;
  const Function G = cv.step_function(ode_of(vdp), 2, 1);
  const auto id = G({{0.3, -0.2}, {0.5}, {0.0}})[0];
  CHECK(id[0] == 0.3);
  CHECK(id[1] == -0.2);
  const auto fwd = G({{0.3, -0.2}, {0.5}, {0.7}})[0];
  const auto back = G({fwd, {0.5}, {-0.7}})[0];
  CHECK(back[0] == Approx(0.3).margin(1e-8));
  CHECK(back[1] == Approx(-0.2).margin(1e-8));

  CvodesOptions bad;
  bad.reltol = -1;
  CHECK_THROWS_AS(Cvodes(bad), std::invalid_argument);
  bad = {};
  bad.max_steps = 0;
  CHECK_THROWS_AS(Cvodes(bad), std::invalid_argument);
  CHECK_THROWS_AS(cv.step(ode_of(vdp), sym::symbols("x", 2), sym::symbols("u", 1), Expr(0.1)),
                  std::logic_error);
  CHECK_THROWS_AS(cv.step_function(ode_of(vdp), 3, 1), std::invalid_argument);
  CvodesOptions lm;
  lm.hessian = CvodesOptions::Hessian::limited_memory;
  const Function L = Cvodes(lm).step_function(ode_of(vdp), 2, 1);
  CHECK_FALSE(L.has_hessian());
  CHECK_THROWS_AS(L.lagrangian_hessian({0, 1, 2}, -1, 0), std::logic_error);
}

TEST_CASE("multiple shooting with cvodes: exact NLP derivatives in every time mode",
          "[cvodes][transcription]") {
  auto cvodes = std::make_shared<Cvodes>(tight());
  transcriptions::MultipleShooting ms;
  nlp::DerivativeCheckOptions opt;
  opt.step = 1e-5;
  auto check_at = [&](nlp::Problem& nlp, const std::vector<std::pair<int, double>>& positive) {
    for (unsigned seed : {1u, 2u}) {
      auto z = random_point(nlp.n_var(), seed);
      for (auto [i, v] : positive) z[static_cast<std::size_t>(i)] = v * (1 + 0.1 * seed);
      const auto report = nlp::check_derivatives(nlp, z, opt);
      INFO(report.summary());
      CHECK(report.ok);
      CHECK(report.jacobian.checked);
      CHECK(report.hessian.checked);
    }
  };
  // The same NLP through RK4 with fine substeps: equal values at the same point.
  auto same_values = [&](const ocp::Problem& pb, const std::vector<std::pair<int, double>>& pos) {
    auto a = ms.transcribe(pb, cvodes);
    auto b = ms.transcribe(pb, std::make_shared<integrators::Rk4>(100));
    REQUIRE(a->nlp().n_var() == b->nlp().n_var());
    REQUIRE(a->nlp().n_con() == b->nlp().n_con());
    auto z = random_point(a->nlp().n_var(), 9, -0.5, 0.5);
    for (auto [i, v] : pos) z[static_cast<std::size_t>(i)] = v;
    double fa = 0, fb = 0;
    std::vector<double> ga(a->nlp().n_con()), gb(ga.size());
    REQUIRE(a->nlp().eval_f(z, fa));
    REQUIRE(b->nlp().eval_f(z, fb));
    REQUIRE(a->nlp().eval_g(z, ga));
    REQUIRE(b->nlp().eval_g(z, gb));
    CHECK(fa == Approx(fb).epsilon(1e-8));
    CHECK(rel_diff(ga, gb) < 1e-8);
    check_at(a->nlp(), pos);
  };
  SECTION("double integrator, fixed T, running cost") {
    same_values(double_integrator_problem(fixed_horizon(3, 1.5)), {});
  }
  SECTION("brachistochrone, free T, running cost") {
    ocp::Problem pb = brachistochrone_problem(3);
    pb.add_term(std::make_shared<FnTerm>(
        "running", ocp::Placement::intervals(),
        [](const ocp::Stage& s) { return running_output(s.x[2] * s.x[2] * sym::sin(s.u[0])); },
        true));
    auto d = transcriptions::MultipleShooting().transcribe(pb, cvodes);
    auto* msd = dynamic_cast<transcriptions::MultipleShootingDiscretization*>(d.get());
    REQUIRE(msd != nullptr);
    same_values(pb, {{msd->layout().p(), 1.5}});
  }
  SECTION("pendulum, per-interval dt, stage parameters in the running cost") {
    const int N = 3;
    ocp::Problem pb(std::make_shared<Pendulum>());
    ocp::Horizon h;
    h.intervals = N;
    h.mode = ocp::TimeMode::per_interval;
    h.dt_min = 0.05;
    h.dt_max = 1;
    h.dt_guess = 0.2;
    pb.set_horizon(h);
    auto running = std::make_shared<FnTerm>(
        "running", ocp::Placement::intervals(),
        [](const ocp::Stage& s) {
          return running_output(s.u[0] * s.u[0] * s.x[0] * s.params[0] + s.dt * s.x[1]);
        },
        true);
    running->with_stage_params(1, [](int node, std::span<double> v) { v[0] = 1.0 + node; });
    pb.add_term(running);
    auto d = transcriptions::MultipleShooting().transcribe(pb, cvodes);
    auto* msd = dynamic_cast<transcriptions::MultipleShootingDiscretization*>(d.get());
    REQUIRE(msd != nullptr);
    std::vector<std::pair<int, double>> dts;
    for (int k = 0; k < N; ++k) dts.emplace_back(msd->layout().dt(k), 0.3);
    same_values(pb, dts);
  }
  SECTION("hessian: limited_memory gives an NLP without a Hessian") {
    CvodesOptions o = tight();
    o.hessian = CvodesOptions::Hessian::limited_memory;
    auto d = ms.transcribe(double_integrator_problem(fixed_horizon(3, 1.5)),
                           std::make_shared<Cvodes>(o));
    CHECK_FALSE(d->nlp().has_hessian());
    CHECK(d->nlp().hessian_pattern().nnz() == 0);
    const auto report = nlp::check_derivatives(d->nlp(), random_point(d->nlp().n_var(), 3), opt);
    INFO(report.summary());
    CHECK(report.ok);
    CHECK(report.jacobian.checked);
    CHECK_FALSE(report.hessian.checked);
  }
}

TEST_CASE("the cvodes plugin: options and clear config errors", "[cvodes][plugin]") {
  auto registry = build_tree_registry();
  const auto& info = registry.find("integrator", "cvodes");
  CHECK(info.interface == std::string(ocp::Integrator::plugin_interface));
  for (const char* key : {"method", "reltol", "abstol", "max_steps", "hessian"})
    CHECK(info.schema.find(key) != nullptr);
  const auto integ = registry.create<ocp::Integrator>(
      "integrator", "cvodes",
      config::parse("{method: adams, reltol: 1.0e-8, hessian: limited_memory}"));
  CHECK(integ->is_numeric());
  const auto* cv = dynamic_cast<const Cvodes*>(integ.get());
  REQUIRE(cv != nullptr);
  CHECK(cv->options().method == CvodesOptions::Method::adams);
  CHECK(cv->options().reltol == 1e-8);
  CHECK(cv->options().hessian == CvodesOptions::Hessian::limited_memory);
  for (const char* bad : {"{method: rk45}", "{reltol: -1}", "{abstol: 0}", "{max_steps: 0}",
                          "{hessian: bfgs}", "{substeps: 4}"}) {
    INFO(bad);
    CHECK_THROWS_AS(
        (void)registry.create<ocp::Integrator>("integrator", "cvodes", config::parse(bad)),
        config::ConfigError);
  }
  try {
    (void)registry.create<ocp::Integrator>("integrator", "cvodes",
                                           config::parse("{hessian: bfgs}"));
  } catch (const config::ConfigError& e) {
    CHECK_THAT(e.key(), Contains("hessian"));
    CHECK_THAT(e.what(), Contains("limited_memory"));
  }
}

#ifdef BELAY_TEST_HAVE_IPOPT
namespace {

struct Solved {
  double objective = 0, seconds = 0;
  int iterations = 0;
  bool success = false, has_hessian = true;
};

Solved solve_config(const std::string& file, std::vector<std::string> sets) {
  auto registry = build_tree_registry();
  sets.emplace_back("solver.options={tol: 1.0e-8, print_level: 0, sb: 'yes'}");
  run::Setup s = run::load_setup(std::string(BELAY_TEST_SOURCE_DIR) + "/" + file, sets, registry);
  const auto t0 = std::chrono::steady_clock::now();
  auto disc = s.transcription->transcribe(*s.problem, s.integrator);
  const nlp::Result r = s.solver->solve(disc->nlp());
  Solved out;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.success = r.stats.success;
  out.objective = r.stats.objective;
  out.iterations = r.stats.iterations;
  out.has_hessian = disc->nlp().has_hessian();
  return out;
}

}  // namespace

TEST_CASE("B2 Van der Pol: multiple shooting with cvodes solves it", "[cvodes][ipopt]") {
  const Solved rk4 =
      solve_config("benchmarks/problems/van_der_pol.yaml", {"integrator.options.substeps=40"});
  const Solved exact = solve_config("benchmarks/problems/van_der_pol_cvodes.yaml", {});
  const Solved lbfgs = solve_config("benchmarks/problems/van_der_pol_cvodes.yaml",
                                    {"integrator.options.hessian=limited_memory"});
  INFO("rk4 " << rk4.objective << " (" << rk4.iterations << " it, " << rk4.seconds << " s), cvodes "
              << exact.objective << " (" << exact.iterations << " it, " << exact.seconds
              << " s), limited memory " << lbfgs.objective << " (" << lbfgs.iterations << " it, "
              << lbfgs.seconds << " s)");
  REQUIRE(rk4.success);
  REQUIRE(exact.success);
  REQUIRE(lbfgs.success);
  CHECK(exact.has_hessian);
  CHECK_FALSE(lbfgs.has_hessian);
  CHECK(exact.objective == Approx(rk4.objective).epsilon(1e-6));
  CHECK(lbfgs.objective == Approx(exact.objective).epsilon(1e-5));
}

// N = 20 instead of 100, and the limited-memory Hessian: exact second-order sensitivities cost
// n^2 / 2 sensitivity vectors (190 here, about 0.2 s per interval and Hessian; see
// docs/benchmarks.md), too slow for a test. (With N = 10 the problem has other local minima.)
TEST_CASE("B4 hanging chain (n = 2): multiple shooting with cvodes solves it", "[cvodes][ipopt]") {
  const Solved rk4 = solve_config("benchmarks/problems/hanging_chain_n2.yaml",
                                  {"integrator.options.substeps=16", "horizon.intervals=20"});
  const Solved lbfgs =
      solve_config("benchmarks/problems/hanging_chain_n2_cvodes.yaml",
                   {"horizon.intervals=20", "integrator.options.hessian=limited_memory"});
  INFO("rk4 " << rk4.objective << " (" << rk4.iterations << " it, " << rk4.seconds
              << " s), cvodes limited memory " << lbfgs.objective << " (" << lbfgs.iterations
              << " it, " << lbfgs.seconds << " s)");
  REQUIRE(rk4.success);
  REQUIRE(lbfgs.success);
  CHECK_FALSE(lbfgs.has_hessian);
  // RK4 with 16 substeps of 0.0125 s is itself about 3e-5 away from the exact flow here.
  CHECK(lbfgs.objective == Approx(rk4.objective).epsilon(1e-4));
}
#endif
