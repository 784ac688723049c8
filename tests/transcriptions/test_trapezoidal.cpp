// Tests of trapezoidal collocation (transcriptions/trapezoidal), the third transcription on the
// kit: sizes and layout, exactness on a solution the rule integrates exactly, the running-cost
// quadrature, exact derivatives against finite differences in every time mode, the refusal of a
// Lie-group model (and its use by multiple shooting), the plugin, and B1 / B3 solved with Ipopt.
#include <belay/plugin.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <stdexcept>

#include "belay/integrators/rk4.hpp"
#include "belay/run/setup.hpp"
#include "belay/transcriptions/direct_collocation.hpp"
#include "belay/transcriptions/multiple_shooting.hpp"
#include "belay/transcriptions/trapezoidal.hpp"
#include "test_helpers.hpp"

using namespace belay;
using namespace belay::test;
using transcriptions::NodeDiscretization;

namespace {

std::unique_ptr<NodeDiscretization> trapezoid(const ocp::Problem& pb) {
  auto d = transcriptions::Trapezoidal().transcribe(pb, nullptr);
  auto* t = dynamic_cast<NodeDiscretization*>(d.get());
  REQUIRE(t != nullptr);
  (void)d.release();
  return std::unique_ptr<NodeDiscretization>(t);
}

// The double integrator, stepping itself by explicit Euler as a "Lie group" would: a model with
// its own discrete_step().
class SelfStepping final : public ocp::Model {
 public:
  std::string name() const override { return "self_stepping"; }
  ocp::VariableSet states() const override { return DoubleIntegrator().states(); }
  ocp::VariableSet controls() const override { return DoubleIntegrator().controls(); }
  sym::VectorX dynamics(const sym::VectorX& x, const sym::VectorX& u) const override {
    return DoubleIntegrator().dynamics(x, u);
  }
  bool has_discrete_step() const override { return true; }
  std::optional<sym::VectorX> discrete_step(const sym::VectorX& x, const sym::VectorX& u,
                                            const sym::Expr& h) const override {
    return sym::VectorX(x + h * dynamics(x, u));
  }
};

}  // namespace

TEST_CASE("trapezoidal: sizes, layout and row order", "[trapezoidal]") {
  const int N = 5;
  auto d = trapezoid(double_integrator_problem(fixed_horizon(N, 1.0)));
  const auto& L = d->layout();
  auto& nlp = d->nlp();
  CHECK(L.n_inner == 0);
  CHECK(nlp.n_var() == N * (2 + 1) + 2);  // the size of multiple shooting's NLP
  CHECK(nlp.n_con() == N * 2 + 2);        // defects, then the initial rows
  const auto blocks = nlp.constraint_blocks();
  REQUIRE(blocks.size() == 2);
  CHECK(blocks[0].name == "trapezoidal_defect");
  CHECK(blocks[0].offset == 0);
  CHECK(blocks[0].size == N * 2);
  CHECK(blocks[1].name == "initial");
  // Defect row of p in interval 1 reads p_1, v_1, p_2, v_2 (and not the control: p' = v).
  const auto& J = nlp.jacobian_pattern();
  const int row = 2 * 1;
  CHECK(find(J, row, L.x(1)) >= 0);
  CHECK(find(J, row, L.x(1) + 1) >= 0);
  CHECK(find(J, row, L.x(2)) >= 0);
  CHECK(find(J, row, L.x(2) + 1) >= 0);
  CHECK(find(J, row, L.u(1)) < 0);
  CHECK(find(J, row + 1, L.u(1)) >= 0);  // the v row reads a
}

TEST_CASE("trapezoidal: defects vanish where the rule is exact", "[trapezoidal]") {
  // p' = v, v' = a, constant a: v is linear in t, so p_{k+1} - p_k = h (v_k + v_{k+1}) / 2 holds
  // exactly; the rule then gives the quadratic p(t) exactly at the nodes.
  const int N = 4;
  const double T = 1.6, a = -0.9, p0 = 0.2, v0 = 0.7;
  ocp::Problem pb(std::make_shared<DoubleIntegrator>());
  pb.set_horizon(fixed_horizon(N, T));
  auto d = trapezoid(pb);
  const auto& L = d->layout();
  std::vector<double> z(static_cast<std::size_t>(d->nlp().n_var()), 0.0);
  for (int k = 0; k <= N; ++k) {
    const double t = k * T / N;
    z[static_cast<std::size_t>(L.x(k))] = p0 + v0 * t + 0.5 * a * t * t;
    z[static_cast<std::size_t>(L.x(k)) + 1] = v0 + a * t;
    if (k < N) z[static_cast<std::size_t>(L.u(k))] = a;
  }
  std::vector<double> g(static_cast<std::size_t>(d->nlp().n_con()));
  REQUIRE(d->nlp().eval_g(z, g));
  for (double v : g) CHECK(std::abs(v) < 1e-14);
  // A wrong end state is seen: the defect is the error itself.
  z[static_cast<std::size_t>(L.x(N))] += 1e-3;
  REQUIRE(d->nlp().eval_g(z, g));
  CHECK(g[static_cast<std::size_t>(2 * (N - 1))] == Approx(1e-3).epsilon(1e-9));
}

TEST_CASE("trapezoidal: running costs by the trapezoid rule", "[trapezoidal]") {
  const int N = 4;
  const double T = 2.0, h = T / N;
  ocp::Problem pb(std::make_shared<Clock>());
  pb.set_horizon(fixed_horizon(N, T));
  pb.add_term(std::make_shared<FnTerm>(
      "quadrature", ocp::Placement::all_nodes(),
      [](const ocp::Stage& s) { return running_output(s.x[0] * s.x[0] * s.x[0]); }));
  auto d = trapezoid(pb);
  std::vector<double> z(static_cast<std::size_t>(d->nlp().n_var()), 0.0);
  for (int k = 0; k <= N; ++k) z[static_cast<std::size_t>(d->layout().x(k))] = k * h;
  double f = 0, expect = 0;
  for (int k = 0; k < N; ++k) expect += h / 2 * (std::pow(k * h, 3) + std::pow((k + 1) * h, 3));
  REQUIRE(d->nlp().eval_f(z, f));
  CHECK(f == Approx(expect).epsilon(1e-14));
  CHECK(std::abs(f - std::pow(T, 4) / 4) > 1e-3);  // second order: not the exact integral
  for (const auto& fam : d->nlp().families())
    if (fam.name == "quadrature") CHECK(fam.cost_instances == N);
}

TEST_CASE("trapezoidal: exact derivatives equal finite differences", "[trapezoidal]") {
  SECTION("cart-pole, fixed T") {
    auto d = trapezoid(cart_pole_problem(6));
    check_derivatives_at_random_points(d->nlp());
  }
  SECTION("brachistochrone, free T") {
    auto d = trapezoid(brachistochrone_problem(5));
    check_derivatives_at_random_points(d->nlp(), {{d->layout().p(), 1.5}});
  }
  SECTION("pendulum with a running cost, per-interval dt") {
    ocp::Problem pb(std::make_shared<Pendulum>());
    ocp::Horizon h;
    h.intervals = 4;
    h.mode = ocp::TimeMode::per_interval;
    h.dt_min = 0.01;
    h.dt_max = 1;
    h.dt_guess = 0.2;
    pb.set_horizon(h);
    pb.add_term(std::make_shared<FnTerm>(
        "effort", ocp::Placement::intervals(),
        [](const ocp::Stage& s) { return running_output(s.x[0] * s.x[1] + s.u[0] * s.u[0]); },
        true));
    auto d = trapezoid(pb);
    std::vector<std::pair<int, double>> dts;
    for (int k = 0; k < h.intervals; ++k) dts.emplace_back(d->layout().dt(k), 0.3);
    check_derivatives_at_random_points(d->nlp(), dts);
  }
}

TEST_CASE("a model's own discrete step: used by multiple shooting, refused by collocation",
          "[trapezoidal][collocation][transcription]") {
  ocp::Problem pb(std::make_shared<SelfStepping>());
  pb.set_horizon(fixed_horizon(3, 0.6));
  // Multiple shooting steps it by the model's Euler, not by RK4.
  auto ms = transcriptions::MultipleShooting().transcribe(pb, std::make_shared<integrators::Rk4>());
  std::vector<double> z = random_point(ms->nlp().n_var(), 7);
  std::vector<double> g(static_cast<std::size_t>(ms->nlp().n_con()));
  REQUIRE(ms->nlp().eval_g(z, g));
  const double h = 0.2;  // row 0: p_0 + h v_0 - p_1
  CHECK(g[0] == Approx(z[0] + h * z[1] - z[3]).epsilon(1e-14));
  CHECK(g[1] == Approx(z[1] + h * z[2] - z[4]).epsilon(1e-14));
  // Collocation cannot honour it, and says so.
  std::vector<std::unique_ptr<ocp::Transcription>> collocations;
  collocations.push_back(std::make_unique<transcriptions::Trapezoidal>());
  collocations.push_back(std::make_unique<transcriptions::DirectCollocation>(
      transcriptions::CollocationMethod::radau, 2));
  for (const auto& t : collocations) {
    CHECK_FALSE(t->honours_discrete_step());
    CHECK_THROWS_WITH(t->transcribe(pb, nullptr),
                      Catch::Matchers::StartsWith(t->name() + ": the model 'self_stepping'") &&
                          Catch::Matchers::Contains("Lie group"));
  }
  CHECK(transcriptions::MultipleShooting().honours_discrete_step());
}

namespace {
plugin::Registry build_tree_registry() {
  return plugin::Registry(plugin::SearchOptions::only({BELAY_TEST_PLUGIN_DIR}));
}
}  // namespace

TEST_CASE("trapezoidal loads as a plugin", "[trapezoidal][plugin]") {
  const auto registry = build_tree_registry();
  const auto& info = registry.find("transcription", "trapezoidal");
  CHECK(info.schema.options().empty());
  auto t = registry.create<ocp::Transcription>("trapezoidal");
  REQUIRE(t);
  CHECK(t->name() == "trapezoidal");
  auto d = t->transcribe(double_integrator_problem(fixed_horizon(4, 1.0)), nullptr);
  CHECK(d->nlp().n_con() == 4 * 2 + 2);
}

#ifdef BELAY_TEST_HAVE_IPOPT
namespace {
struct Solved {
  double objective = 0, T = 0;
  bool success = false;
  int iterations = 0;
};
Solved solve_config(const std::string& file, std::vector<std::string> sets) {
  auto registry = build_tree_registry();
  sets.emplace_back("solver.options={tol: 1.0e-8, print_level: 0, sb: 'yes'}");
  run::Setup s = run::load_setup(std::string(BELAY_TEST_SOURCE_DIR) + "/" + file, sets, registry);
  auto disc = s.transcription->transcribe(*s.problem, s.integrator);
  const nlp::Result r = s.solver->solve(disc->nlp());
  return {r.stats.objective, disc->trajectories(r.solution.x).time.back(), r.stats.success,
          r.stats.iterations};
}
}  // namespace

TEST_CASE("B1 and B3 with trapezoidal collocation", "[trapezoidal][ipopt]") {
  const Solved ms = solve_config("benchmarks/problems/cart_pole.yaml", {});
  const Solved tr =
      solve_config("benchmarks/problems/cart_pole.yaml", {"transcription.plugin=trapezoidal"});
  INFO("ms " << ms.objective << ", trapezoidal " << tr.objective << " (" << tr.iterations
             << " it)");
  REQUIRE(ms.success);
  REQUIRE(tr.success);
  CHECK(tr.objective == Approx(ms.objective).epsilon(1e-2));
  const Solved b3 = solve_config("benchmarks/problems/brachistochrone.yaml",
                                 {"transcription.plugin=trapezoidal"});
  REQUIRE(b3.success);
  CHECK(b3.T == Approx(1.8016).margin(1e-3));
}
#endif
