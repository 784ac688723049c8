#include <catch2/catch.hpp>

#include "belay/config/error.hpp"
#include "belay/config/load.hpp"
#include "belay/nlp/solver.hpp"
#include "belay/plugin.hpp"
#include "test_problems.hpp"

using namespace belay;

namespace {

plugin::Registry registry() {
  const auto o = plugin::SearchOptions::only({IPOPT_PLUGIN_DIR});
  return plugin::Registry(o);
}

}  // namespace

TEST_CASE("The ipopt plugin is found with Ipopt's options as its schema", "[ipopt][plugin]") {
  const auto r = registry();
  const plugin::PluginInfo& info = r.find("nlp_solver", "ipopt");
  CHECK(info.interface == nlp::Solver::plugin_interface);
  CHECK_THAT(info.version, Catch::Contains("ipopt-3.11"));
  const config::Option* tol = info.schema.find("tol");
  REQUIRE(tol != nullptr);
  CHECK(tol->type() == config::Type::real);
  CHECK_THAT(tol->doc(), Catch::Contains("Ipopt default: 1e-08"));
  const config::Option* mu = info.schema.find("mu_strategy");
  REQUIRE(mu != nullptr);
  CHECK(mu->type() == config::Type::enumeration);
}

TEST_CASE("The ipopt plugin solves with options from a config", "[ipopt][plugin]") {
  const auto r = registry();
  auto solver = r.create<nlp::Solver>(
      "ipopt", config::parse("{print_level: 0, sb: yes, tol: 1.0e-9, mu_strategy: adaptive}"),
      "solver.options");
  REQUIRE(solver);
  CHECK(solver->name() == "ipopt");
  nlp::test::Hs071 p;
  const auto result = solver->solve(p);
  CHECK(result.stats.status == "Solve_Succeeded");
  CHECK(result.stats.objective == Approx(nlp::test::Hs071::f_star).epsilon(1e-7));
}

TEST_CASE("Wrong Ipopt options in a config are config errors at the option", "[ipopt][plugin]") {
  const auto r = registry();
  auto create = [&](const char* yaml) {
    (void)r.create<nlp::Solver>("ipopt", config::parse(yaml, "problem.yaml"), "solver.options");
  };
  CHECK_THROWS_WITH(create("{max_iterations: 3}"), Catch::Contains("max_iterations"));
  CHECK_THROWS_WITH(create("{mu_strategy: fastest}"), Catch::Contains("mu_strategy"));
  CHECK_THROWS_WITH(create("{max_iter: -1}"), Catch::Contains("max_iter"));
  // tol > 0 is strict: the schema says >= 0, Ipopt refuses 0 when the solver is built.
  CHECK_THROWS_AS(create("{tol: 0}"), config::ConfigError);
  CHECK_THROWS_WITH(create("{tol: 0}"), Catch::Contains("tol") && Catch::Contains("problem.yaml"));
}
