// Loading the integrators and multiple shooting through plugin::Registry (the build tree's
// plugins).
#include <belay/config.hpp>
#include <belay/plugin.hpp>
#include <catch2/catch.hpp>

#include "belay/integrators/rk4.hpp"
#include "belay/sym/function.hpp"
#include "belay/transcriptions/multiple_shooting.hpp"
#include "test_models.hpp"

using namespace belay;
using namespace belay::test;
namespace cfg = belay::config;

namespace {

plugin::Registry build_tree_registry() {
  const auto o = plugin::SearchOptions::only({BELAY_TEST_PLUGIN_DIR});
  return plugin::Registry(o);
}

std::vector<double> step_at(const ocp::Integrator& integ, double x0, double h0) {
  const VectorX x = sym::symbols("x", 1);
  const Expr h = Expr::symbol("h");
  using sym::sin;
  const VectorX xn = integ.step([](const VectorX& y, const VectorX&) { return vec({sin(y[0])}); },
                                x, VectorX(0), h);
  sym::Function f("step", {{"x", x}, {"h", h}}, {{"xn", xn}});
  return f({{x0}, {h0}})[0];
}

}  // namespace

TEST_CASE("the integrator plugins load by name with validated substeps", "[integrator][plugin]") {
  const auto registry = build_tree_registry();
  std::vector<std::string> names;
  for (const auto& info : registry.list("integrator")) names.push_back(info.name);
  CHECK(std::find(names.begin(), names.end(), "euler") != names.end());
  CHECK(std::find(names.begin(), names.end(), "rk4") != names.end());
  const auto& info = registry.find("integrator", "rk4");
  CHECK(info.interface == ocp::Integrator::plugin_interface);
  REQUIRE(info.schema.find("substeps") != nullptr);

  const auto rk4 = registry.create<ocp::Integrator>("rk4", cfg::parse("{substeps: 3}"));
  REQUIRE(rk4);
  CHECK(rk4->name() == "rk4");
  CHECK(step_at(*rk4, 0.3, 0.5) == step_at(integrators::Rk4(3), 0.3, 0.5));
  CHECK(step_at(*rk4, 0.3, 0.5) != step_at(integrators::Rk4(1), 0.3, 0.5));
  const auto euler = registry.create<ocp::Integrator>("euler");
  CHECK(euler->name() == "euler");
  CHECK(step_at(*euler, 0.3, 0.5)[0] == Approx(0.3 + 0.5 * std::sin(0.3)));

  CHECK_THROWS_AS((void)registry.create<ocp::Integrator>("rk4", cfg::parse("{substeps: 0}")),
                  cfg::ConfigError);
  CHECK_THROWS_AS((void)registry.create<ocp::Integrator>("euler", cfg::parse("{substeps: 1.5}")),
                  cfg::ConfigError);
  CHECK_THROWS_AS((void)registry.create<ocp::Integrator>("rk4", cfg::parse("{method: x}")),
                  cfg::ConfigError);
}

TEST_CASE("multiple shooting loads as a plugin and transcribes with a plugin integrator",
          "[transcription][plugin]") {
  const auto registry = build_tree_registry();
  const auto ms = registry.create<ocp::Transcription>("multiple_shooting");
  REQUIRE(ms);
  CHECK(ms->name() == "multiple_shooting");
  CHECK(registry.create<ocp::Transcription>("multiple_shooting", cfg::parse("{}")));
  CHECK_THROWS_AS((void)registry.create<ocp::Transcription>("multiple_shooting",
                                                            cfg::parse("{integrator: rk4}")),
                  cfg::ConfigError);
  const auto rk4 = registry.create<ocp::Integrator>("rk4");
  const ocp::Problem pb = cart_pole_problem(10);
  const auto d = ms->transcribe(pb, rk4);
  CHECK(d->nlp().n_var() == 11 * 4 + 10);
  CHECK(d->nlp().n_con() == 10 * 4);
  std::vector<double> z(static_cast<std::size_t>(d->nlp().n_var()));
  d->nlp().initial_guess(z);
  const auto t = d->trajectories(z);
  CHECK(t.x(1, 10) == Approx(std::numbers::pi));
  CHECK(t.time.back() == Approx(2.0));
}
