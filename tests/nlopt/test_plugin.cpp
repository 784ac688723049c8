// The nlopt plugin through the registry, and B2 (Van der Pol) from its configs: NLopt's SLSQP and
// AUGLAG against Ipopt.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "belay/config/error.hpp"
#include "belay/config/load.hpp"
#include "belay/nlp/solver.hpp"
#include "belay/plugin.hpp"
#include "belay/run/setup.hpp"
#include "test_problems.hpp"

using namespace belay;

namespace {

// One registry for the whole run: an exception thrown by a plugin's library (its type and
// message live there) must be caught before the registry unloads that library.
plugin::Registry& registry() {
  static plugin::Registry r = [] {
    const auto o = plugin::SearchOptions::only({BELAY_TEST_PLUGIN_DIR});
    return plugin::Registry(o);
  }();
  return r;
}

struct Solved {
  std::string solver, status;
  bool success = false;
  double objective = 0, violation = 0, wall_time = 0;
  int iterations = 0, n_var = 0, n_con = 0, n_eval_f = 0;
  double eval_time = 0;
};

Solved solve_config(const std::string& file, const std::vector<std::string>& sets = {}) {
  auto& r = registry();
  run::Setup s = run::load_setup(std::string(BELAY_TEST_SOURCE_DIR) + "/" + file, sets, r);
  REQUIRE(s.solver);
  auto disc = s.transcription->transcribe(*s.problem, s.integrator);
  const nlp::Result res = s.solver->solve(disc->nlp());
  return {s.solver->name(),
          res.stats.status,
          res.stats.success,
          res.stats.objective,
          res.stats.constraint_violation,
          res.stats.wall_time,
          res.stats.iterations,
          disc->nlp().n_var(),
          disc->nlp().n_con(),
          res.stats.n_eval_f,
          res.stats.eval_time};
}

}  // namespace

TEST_CASE("The nlopt plugin is found with its options as its schema", "[nlopt][plugin]") {
  const auto& r = registry();
  const plugin::PluginInfo& info = r.find("nlp_solver", "nlopt");
  CHECK(info.interface == nlp::Solver::plugin_interface);
  CHECK_THAT(info.version, Catch::Contains("nlopt-2.7"));
  const config::Option* alg = info.schema.find("algorithm");
  REQUIRE(alg != nullptr);
  CHECK(alg->type() == config::Type::enumeration);
  CHECK(alg->allowed() == std::vector<std::string>{"slsqp", "auglag"});
  const config::Option* maxn = info.schema.find("max_variables");
  REQUIRE(maxn != nullptr);
  CHECK(maxn->type() == config::Type::integer);
  REQUIRE(info.schema.find("ftol_rel") != nullptr);
  CHECK(info.schema.find("ftol_rel")->type() == config::Type::real);
}

TEST_CASE("The nlopt plugin solves with options from a config", "[nlopt][plugin]") {
  const auto& r = registry();
  for (const char* yaml : {"{algorithm: slsqp, ftol_rel: 1.0e-12}",
                           "{algorithm: auglag, local: slsqp, maxeval: 5000}"}) {
    INFO(yaml);
    auto solver = r.create<nlp::Solver>("nlopt", config::parse(yaml), "solver.options");
    REQUIRE(solver);
    CHECK(solver->name() == "nlopt");
    nlp::test::Hs071 p;
    const auto result = solver->solve(p);
    CHECK(result.stats.success);
    CHECK(result.stats.objective == Approx(nlp::test::Hs071::f_star).epsilon(1e-5));
  }
}

TEST_CASE("Wrong NLopt options in a config are config errors at the option", "[nlopt][plugin]") {
  const auto& r = registry();
  auto create = [&](const char* yaml) {
    (void)r.create<nlp::Solver>("nlopt", config::parse(yaml, "problem.yaml"), "solver.options");
  };
  CHECK_THROWS_AS(create("{tol: 1.0e-8}"), config::ConfigError);
  CHECK_THROWS_WITH(create("{tol: 1.0e-8}"), Catch::Contains("tol"));
  CHECK_THROWS_WITH(create("{algorithm: cobyla}"),
                    Catch::Contains("algorithm") && Catch::Contains("problem.yaml"));
  CHECK_THROWS_WITH(create("{max_variables: -1}"), Catch::Contains("max_variables"));
  CHECK_THROWS_WITH(create("{maxeval: 1.5}"), Catch::Contains("maxeval"));
  CHECK_THROWS_WITH(create("{local: [lbfgs]}"), Catch::Contains("local"));
}

TEST_CASE("B2 Van der Pol: NLopt's SLSQP reaches Ipopt's objective within 1e-6",
          "[nlopt][plugin][b2]") {
  const Solved ipopt = solve_config("benchmarks/problems/van_der_pol.yaml",
                                    {"solver.options={tol: 1.0e-8, print_level: 0, sb: 'yes'}"});
  const Solved slsqp = solve_config("benchmarks/problems/van_der_pol_slsqp.yaml");
  const Solved auglag = solve_config("benchmarks/problems/van_der_pol_auglag.yaml");
  auto line = [](const Solved& s) {
    std::ostringstream o;
    o.precision(10);
    o << s.solver << ": " << s.status << ", f = " << s.objective << ", " << s.iterations << " it, "
      << s.n_eval_f << " f evaluations, violation " << s.violation << ", " << s.wall_time
      << " s (eval " << s.eval_time << " s)";
    return o.str();
  };
  INFO(line(ipopt));
  INFO(line(slsqp));
  INFO(line(auglag));
  REQUIRE(ipopt.success);
  CHECK(ipopt.solver == "ipopt");
  CHECK(slsqp.solver == "nlopt");
  CHECK(slsqp.n_var == ipopt.n_var);
  CHECK(slsqp.n_con == ipopt.n_con);
  CHECK(slsqp.success);
  CHECK(slsqp.violation < 1e-8);
  CHECK(slsqp.objective == Approx(ipopt.objective).epsilon(1e-6));
  // AUGLAG gets there too, more loosely (first-order subproblems, penalty updates).
  CHECK(auglag.violation < 1e-6);
  CHECK(auglag.objective == Approx(ipopt.objective).epsilon(1e-4));
}

TEST_CASE("B1 at N = 400 is refused with the option to raise", "[nlopt][plugin]") {
  // B1 at N = 400 (2004 variables): above the default max_variables.
  try {
    (void)solve_config("benchmarks/problems/cart_pole_n400.yaml", {"solver={plugin: nlopt}"});
    FAIL("no refusal");
  } catch (const std::invalid_argument& e) {
    CHECK_THAT(std::string(e.what()),
               Catch::Contains("2004 variables") && Catch::Contains("max_variables"));
  }
}
