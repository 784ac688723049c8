// belay::run replay: a solved result re-evaluated from its result.json holds every constraint; a
// tampered decision vector is caught in the right family; a vector of the wrong size or a file
// that is not a result is refused. Also the named-terms form of a config and dt_per_action.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include <belay/config.hpp>

#include "belay/run/replay.hpp"
#include "belay/run/result.hpp"
#include "belay/run/setup.hpp"

using namespace belay;
using Catch::Matchers::Contains;

namespace {

plugin::Registry& registry() {
  static plugin::Registry r = [] {
    const auto o = plugin::SearchOptions::only({BELAY_TEST_PLUGIN_DIR});
    return plugin::Registry(o);
  }();
  return r;
}

nlohmann::json solve_to_json(const std::string& file, const std::filesystem::path& out) {
  run::Setup s = run::load_setup(file, {}, registry());
  auto d = s.transcription->transcribe(*s.problem, s.integrator);
  const nlp::Result r = s.solver->solve(d->nlp());
  REQUIRE(r.stats.success);
  run::write_result(out, s, *d, r);
  std::ifstream is(out / "result.json");
  return nlohmann::json::parse(is);
}

}  // namespace

TEST_CASE("replay: a solved result holds, a tampered one does not", "[run][replay]") {
  const auto out = std::filesystem::temp_directory_path() / "belay_test_replay";
  const nlohmann::json result = solve_to_json(std::string(BELAY_CLI_DATA_DIR) + "/good.yaml", out);
  run::Setup s = run::setup_from_result(result, registry());
  auto d = s.transcription->transcribe(*s.problem, s.integrator);
  std::vector<double> z = result["decision_vector"].get<std::vector<double>>();
  const run::ReplayReport ok = run::replay(d->nlp(), z);
  CHECK(ok.within(1e-7));
  REQUIRE(ok.families.size() == 3);
  CHECK(ok.families[0].family == "continuity");
  CHECK(ok.families[0].rows == 80);
  CHECK(ok.objective == Approx(result["stats"]["objective"].get<double>()).epsilon(1e-12));
  // The model's quantities at every node: the cart-pole's energy, at rest at the start.
  REQUIRE(result["quantities"]["energy"].size() == 21);
  CHECK(result["quantities"]["energy"][0][0].get<double>() == Approx(-0.3 * 9.81 * 0.5));

  z[4 + 1 + 2] += 0.01;  // x_1[2] (a state of node 1): continuity of intervals 0 and 1 breaks
  const run::ReplayReport bad = run::replay(d->nlp(), z);
  CHECK_FALSE(bad.within(1e-6));
  CHECK(bad.families[0].max_violation > 1e-3);
  CHECK(bad.families[0].worst_row >= 0);
  CHECK(bad.families[1].max_violation < 1e-12);  // initial_state untouched
  const auto j = run::to_json(bad, 1e-6);
  CHECK(j["ok"] == false);
  CHECK(j["families"][0]["ok"] == false);

  z[0] = 30;  // q1 = 30 outside its box [-2, 2]
  const run::ReplayReport box = run::replay(d->nlp(), z);
  CHECK(box.bound_violation == Approx(28));
  CHECK(box.worst_bound == "x_0[0]");

  z.pop_back();
  CHECK_THROWS_WITH(run::replay(d->nlp(), z), Contains("rebuilt NLP has 104 variables"));
  CHECK_THROWS_WITH(run::setup_from_result(nlohmann::json{{"status", "x"}}, registry()),
                    Contains("not a belay result"));
}

TEST_CASE("warm start from a result: sizes checked, provenance written", "[run][warm_start]") {
  const auto out = std::filesystem::temp_directory_path() / "belay_test_warm_start";
  const nlohmann::json result = solve_to_json(std::string(BELAY_CLI_DATA_DIR) + "/good.yaml", out);
  run::Setup s = run::load_setup(std::string(BELAY_CLI_DATA_DIR) + "/good.yaml", {}, registry());
  auto d = s.transcription->transcribe(*s.problem, s.integrator);
  const nlp::Point primal = run::warm_start_from(result, d->nlp(), false);
  CHECK(primal.x == result["decision_vector"].get<std::vector<double>>());
  CHECK(primal.lam_g.empty());
  const nlp::Point both = run::warm_start_from(result, d->nlp(), true);
  CHECK(both.lam_g.size() == static_cast<std::size_t>(d->nlp().n_con()));
  CHECK(both.lam_x.size() == static_cast<std::size_t>(d->nlp().n_var()));
  // From the solution with its multipliers, the same problem takes a few iterations (Ipopt moves
  // the point back into the interior first), fewer than from the guess.
  const nlp::Result again = s.solver->solve(d->nlp(), &both);
  CHECK(again.stats.success);
  CHECK(again.stats.iterations <= 5);
  CHECK(again.stats.iterations < result["stats"]["iterations"].get<int>());
  run::SolveInfo info;
  info.warm_start = "prev.json";
  info.warm_duals = true;
  run::write_result(out / "again", s, *d, again, info);
  std::ifstream is(out / "again" / "result.json");
  const auto j = nlohmann::json::parse(is);
  CHECK(j["warm_start"]["file"] == "prev.json");
  CHECK(j["warm_start"]["duals"] == true);
  CHECK_FALSE(result.contains("warm_start"));
  CHECK_FALSE(j.contains("guess_fit"));
  // A fitted guess (guess.fit_controls) is recorded as given.
  info.guess_fit = nlohmann::json::array({{{"phase", ""}, {"stages", 20}}});
  run::write_result(out / "fitted", s, *d, again, info);
  std::ifstream fs(out / "fitted" / "result.json");
  const auto jf = nlohmann::json::parse(fs);
  CHECK(jf["guess_fit"][0]["stages"] == 20);

  // Another problem's sizes, a missing or a non-number entry: named.
  run::Setup longer =
      run::load_setup(std::string(BELAY_CLI_DATA_DIR) + "/good_30.yaml", {}, registry());
  auto d30 = longer.transcription->transcribe(*longer.problem, longer.integrator);
  CHECK_THROWS_WITH(run::warm_start_from(result, d30->nlp(), false),
                    Contains("the result has 104 variables, the problem 154"));
  nlohmann::json broken = result;
  broken["decision_vector"][3] = nullptr;
  CHECK_THROWS_WITH(run::warm_start_from(broken, d->nlp(), false), Contains("non-number at [3]"));
  broken.erase("multipliers");
  broken["decision_vector"][3] = 0.0;
  CHECK_THROWS_WITH(run::warm_start_from(broken, d->nlp(), true),
                    Contains("no multipliers.constraints"));
}

TEST_CASE("guess from a result on another grid: resampled span by span", "[run][guess_from]") {
  // The cart-pole of good_schedule.yaml (two actions of 10 intervals, one dt per action), solved,
  // then resampled onto twice as many intervals: a coarse-to-fine continuation.
  const auto out = std::filesystem::temp_directory_path() / "belay_test_guess_from";
  const std::string coarse = std::string(BELAY_CLI_DATA_DIR) + "/good_schedule.yaml";
  const nlohmann::json result = solve_to_json(coarse, out);
  run::Setup fine = run::load_setup(
      coarse,
      {"horizon.intervals=40", "horizon.dt_bounds=[0.025, 0.075]", "horizon.dt_guess=0.05",
       "schedule=[{actions: [first, second], intervals: 20}]"},
      registry());
  const ocp::Guess g = run::guess_from_result(result, *fine.problem);
  REQUIRE(g.x.size() == 41);
  REQUIRE(g.u.size() == 40);
  REQUIRE(g.dt.size() == 40);
  const auto& xs = fine.problem->states();
  const auto dt = result["controls"]["dt"].get<std::vector<double>>();
  for (int i = 0; i < xs.size(); ++i) {
    const auto v = result["states"][xs[i].name].get<std::vector<double>>();
    const auto I = static_cast<std::size_t>(i);
    for (std::size_t j = 0; j <= 20; ++j)
      CHECK(g.x[2 * j][I] == Approx(v[j]).margin(1e-12));  // the nodes
    for (std::size_t j = 0; j < 20; ++j)                   // and halfway between them
      CHECK(g.x[2 * j + 1][I] == Approx(0.5 * (v[j] + v[j + 1])).margin(1e-12));
  }
  const auto u = result["controls"][fine.problem->controls()[0].name].get<std::vector<double>>();
  for (std::size_t k = 0; k < 40; ++k) {
    CHECK(g.u[k][0] == Approx(u[k / 2]).margin(1e-12));
    CHECK(g.dt[k] == Approx(0.5 * dt[k / 2]).margin(1e-12));
  }
  // The fine problem from the resampled guess: converged, in fewer iterations than from its own.
  fine.problem->set_guess(g);
  fine.problem->validate();
  auto d = fine.transcription->transcribe(*fine.problem, fine.integrator);
  const nlp::Result warm = fine.solver->solve(d->nlp());
  run::Setup cold = run::load_setup(
      coarse,
      {"horizon.intervals=40", "horizon.dt_bounds=[0.025, 0.075]", "horizon.dt_guess=0.05",
       "schedule=[{actions: [first, second], intervals: 20}]"},
      registry());
  auto dc = cold.transcription->transcribe(*cold.problem, cold.integrator);
  const nlp::Result from_guess = cold.solver->solve(dc->nlp());
  CHECK(warm.stats.success);
  CHECK(from_guess.stats.success);
  CHECK(warm.stats.iterations < from_guess.stats.iterations);

  // Another schedule, a missing state or a non-number: named.
  run::Setup other =
      run::load_setup(coarse, {"schedule=[{actions: [first, third], intervals: 10}]"}, registry());
  CHECK_THROWS_WITH(run::guess_from_result(result, *other.problem),
                    Contains("schedule span 1 is 'third', the result's 'second'"));
  nlohmann::json broken = result;
  broken["states"].erase(xs[0].name);
  CHECK_THROWS_WITH(run::guess_from_result(broken, *fine.problem),
                    Contains("no state '" + xs[0].name + "'"));
  broken = result;
  broken["time"][4] = nullptr;
  CHECK_THROWS_WITH(run::guess_from_result(broken, *fine.problem),
                    Contains("time has a non-number at [4]"));
}

TEST_CASE("coarse overrides: each span's intervals scaled, dt bounds by the ratio",
          "[run][continuation]") {
  const std::string file = std::string(BELAY_CLI_DATA_DIR) + "/good_schedule.yaml";
  run::Setup fine = run::load_setup(file, {}, registry());
  const auto sets = run::coarse_overrides(*fine.problem, 0.5);
  REQUIRE(sets.size() == 4);
  CHECK(sets[0] == "schedule=[{action: first, intervals: 5}, {action: second, intervals: 5}]");
  CHECK(sets[1] == "horizon.intervals=10");
  run::Setup coarse = run::load_setup(file, sets, registry());
  const ocp::Horizon& h = coarse.problem->horizon();
  CHECK(h.intervals == 10);
  CHECK(h.dt_min == Approx(0.1));  // 0.05 x 20 / 10
  CHECK(h.dt_max == Approx(0.3));
  CHECK(h.dt_guess == Approx(0.2));
  REQUIRE(coarse.problem->schedule().spans().size() == 2);
  CHECK(coarse.problem->schedule().spans()[1].n_intervals == 5);
  // No schedule: the horizon's intervals; a span never below one interval.
  run::Setup plain =
      run::load_setup(std::string(BELAY_CLI_DATA_DIR) + "/good.yaml", {}, registry());
  CHECK(run::coarse_overrides(*plain.problem, 0.25) ==
        std::vector<std::string>{"horizon.intervals=5"});
  CHECK(run::coarse_overrides(*fine.problem, 0.01)[0] ==
        "schedule=[{action: first, intervals: 1}, {action: second, intervals: 1}]");
  CHECK_THROWS_WITH(run::coarse_overrides(*fine.problem, 1.0), Contains("in (0, 1)"));
  CHECK_THROWS_WITH(run::coarse_overrides(*fine.problem, 0.97), Contains("not a coarser grid"));
}

TEST_CASE("options/adaptive_barrier.yaml: Ipopt's options merged onto the config's",
          "[run][options]") {
  run::Setup s = run::load_setup(std::string(BELAY_CLI_DATA_DIR) + "/good_adaptive_barrier.yaml",
                                 {}, registry());
  const config::Node* o = s.config.find("solver")->find("options");
  REQUIRE(o != nullptr);
  CHECK(o->find("mu_strategy")->text() == "adaptive");
  CHECK(o->find("bound_mult_init_method")->text() == "mu-based");
  CHECK(o->find("tol")->text() == "1.0e-8");  // the base's own options stay
  // Ipopt accepts them (unknown names or values are refused when the solver is built) and
  // converges with them.
  REQUIRE(s.solver);
  auto d = s.transcription->transcribe(*s.problem, s.integrator);
  CHECK(s.solver->solve(d->nlp()).stats.success);
}

TEST_CASE("replay: named terms keep their order, so the multipliers match the rows",
          "[run][replay]") {
  // JSON objects sort their keys; the rows of named terms (and their multipliers) follow the
  // file's order. The replayed stationarity must be that of the converged solve.
  const auto out = std::filesystem::temp_directory_path() / "belay_test_replay_named";
  const nlohmann::json result =
      solve_to_json(std::string(BELAY_CLI_DATA_DIR) + "/named_terms.yaml", out);
  run::Setup s = run::setup_from_result(result, registry());
  auto d = s.transcription->transcribe(*s.problem, s.integrator);
  const auto z = result["decision_vector"].get<std::vector<double>>();
  const auto lg = result["multipliers"]["constraints"].get<std::vector<double>>();
  const auto lx = result["multipliers"]["bounds"].get<std::vector<double>>();
  const run::ReplayReport r = run::replay(d->nlp(), z, lg, lx);
  REQUIRE(r.families.size() == 3);
  CHECK(r.families[1].family == "initial_state");
  CHECK(r.families[2].family == "final_state");
  CHECK(r.within(1e-7));
  CHECK(r.dual_infeasibility < 1e-6);

  // The same document without its YAML text falls back to the JSON (sorted) form: the rows of
  // "goal" now come first and the multipliers no longer match them.
  nlohmann::json sorted = result;
  sorted.erase("config_yaml");
  run::Setup s2 = run::setup_from_result(sorted, registry());
  auto d2 = s2.transcription->transcribe(*s2.problem, s2.integrator);
  const run::ReplayReport r2 = run::replay(d2->nlp(), z, lg, lx);
  CHECK(r2.families[1].family == "final_state");
  CHECK(r2.dual_infeasibility > 1e-3);
}

TEST_CASE("configs: named terms, a null term, dt_per_action", "[run][config]") {
  // good_schedule.yaml: one dt per action; 2 actions x 9 ties = 18 rows, and the solution has
  // one dt per action.
  const auto out = std::filesystem::temp_directory_path() / "belay_test_schedule";
  const nlohmann::json result =
      solve_to_json(std::string(BELAY_CLI_DATA_DIR) + "/good_schedule.yaml", out);
  bool found = false;
  for (const auto& f : result["nlp"]["families"])
    if (f["family"] == "dt_per_action") {
      found = true;
      CHECK(f["rows"] == 18);
    }
  CHECK(found);
  const auto dt = result["controls"]["dt"].get<std::vector<double>>();
  REQUIRE(dt.size() == 20);
  for (int k = 1; k < 10; ++k) CHECK(dt[k] == Approx(dt[0]).margin(1e-9));
  for (int k = 11; k < 20; ++k) CHECK(dt[k] == Approx(dt[10]).margin(1e-9));
  REQUIRE(result["schedule"].size() == 2);
  CHECK(result["schedule"][1]["action"] == "second");
  CHECK(result["schedule"][1]["first_interval"] == 10);

  // Terms as a map: an overlay reaches one by name, and null removes one.
  const config::Node doc = config::parse(R"(
model: {plugin: cart_pole}
horizon: {intervals: 10, time: fixed, T: 2.0}
terms:
  start: {plugin: initial_state, options: {values: [0, 0, 0, 0]}}
  effort: {plugin: regularization, options: {variables: [u], at: intervals}}
  gone: null
transcription: {plugin: multiple_shooting}
integrator: {plugin: rk4}
)",
                                         "named.yaml");
  const run::Setup s = run::build_setup(doc, registry());
  REQUIRE(s.problem->terms().size() == 2);
  CHECK(s.problem->terms()[1]->family() == "regularization");
  bool named_role = false;
  for (const auto& p : s.plugins) named_role |= p.role == "terms.effort";
  CHECK(named_role);
  try {
    (void)run::build_setup(
        config::parse("model: {plugin: cart_pole}\nhorizon: {intervals: 4, T: 1}\n"
                      "terms:\n  start: {plugin: initial_state, options: "
                      "{values: [0, 0, 0, 0], valuez: 1}}\ntranscription: {plugin: "
                      "multiple_shooting}\n",
                      "bad.yaml"),
        registry());
    FAIL("no ConfigError");
  } catch (const config::ConfigError& e) {
    CHECK(e.key() == "terms.start.options.valuez");
    CHECK(e.line() == 4);
  }
}
