// Problems in phases (core/run/phases, examples/phases): the phased NLP against its phases' own
// NLPs, the linkage rows, time chaining, bad input; with Ipopt the two-phase brachistochrone
// (multiple shooting + RK4, then Radau), the three-phase Goddard rocket and a two-stage rocket
// whose mass drops at the linkage, replayed from its result.json on every row.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "belay/config/load.hpp"
#include "belay/run/phases.hpp"
#include "belay/run/replay.hpp"
#include "belay/run/result.hpp"
#include "belay/run/setup.hpp"

namespace run = belay::run;
namespace nlp = belay::nlp;
namespace cfg = belay::config;
using Catch::Matchers::Contains;

namespace {

belay::plugin::Registry& registry() {
  static belay::plugin::Registry r(belay::plugin::SearchOptions::only({BELAY_TEST_PLUGIN_DIR}));
  return r;
}

std::string source(const std::string& file) {
  return std::string(BELAY_TEST_SOURCE_DIR) + "/" + file;
}

run::Setup load(const std::string& file, const std::vector<std::string>& sets = {}) {
  return run::load_setup(source(file), sets, registry());
}

// A phased config from text (phases of the brachistochrone, 4 intervals each).
run::Setup from_text(const std::string& yaml) {
  return run::build_setup(cfg::parse(yaml, "phased.yaml"), registry());
}

const char* two_phases = R"(
phases:
  - name: a
    model: {plugin: brachistochrone}
    horizon: {intervals: 4, time: free, T: 0.5, T_bounds: [0.1, 1]}
    transcription: {plugin: multiple_shooting}
    integrator: {plugin: rk4}
  - name: b
    model: {plugin: brachistochrone}
    horizon: {intervals: 3, time: fixed, T: 0.5}
    transcription: {plugin: trapezoidal}
)";

cfg::ConfigError error_of(const std::string& yaml) {
  try {
    (void)from_text(yaml);
  } catch (const cfg::ConfigError& e) {
    return e;
  }
  FAIL("no ConfigError");
  throw std::logic_error("unreachable");
}

}  // namespace

TEST_CASE("phases: the phased NLP is its phases' NLPs and the linkage rows", "[phases]") {
  const run::Setup s = from_text(two_phases);
  REQUIRE(s.phased);
  CHECK(!s.problem);
  REQUIRE(s.phased->phases.size() == 2);
  auto disc = run::transcribe(s);
  auto* phased = dynamic_cast<run::PhasedDiscretization*>(disc.get());
  REQUIRE(phased);
  // Each phase's own NLP, by its own transcription.
  auto da = s.phased->phases[0].setup.transcription->transcribe(
      *s.phased->phases[0].setup.problem, s.phased->phases[0].setup.integrator);
  auto db = s.phased->phases[1].setup.transcription->transcribe(
      *s.phased->phases[1].setup.problem, s.phased->phases[1].setup.integrator);
  const int na = da->nlp().n_var(), nb = db->nlp().n_var();
  CHECK(na == 4 * (3 + 1) + 3 + 1);  // x_k, u_k; x_N; T
  CHECK(nb == 3 * (3 + 1) + 3);
  nlp::StagedProblem& all = disc->nlp();
  CHECK(all.n_var() == na + nb);
  CHECK(all.n_con() == da->nlp().n_con() + db->nlp().n_con() + 3);  // + continuity of x, y, v
  CHECK(phased->linkage_rows() == 3);
  CHECK(phased->parts()[1].var_offset == na);
  CHECK(all.stage_structure() == nullptr);
  CHECK_THAT(all.stage_structure_error(), Contains("phased problem"));
  const auto fams = all.families();
  CHECK(fams.front().name == "a.continuity");
  CHECK(fams.back().name == "a>b.continuity");
  CHECK(fams.back().rows == 3);
  // Values: the phases' rows where they were, the linkage x_b,0 - x_a,N after them.
  std::vector<double> z(static_cast<std::size_t>(all.n_var()));
  for (std::size_t i = 0; i < z.size(); ++i) z[i] = 0.1 + 0.01 * static_cast<double>(i);
  std::vector<double> g(static_cast<std::size_t>(all.n_con()));
  std::vector<double> ga(static_cast<std::size_t>(da->nlp().n_con()));
  REQUIRE(all.eval_g(z, g));
  REQUIRE(da->nlp().eval_g(std::span<const double>(z).first(static_cast<std::size_t>(na)), ga));
  for (std::size_t i = 0; i < ga.size(); ++i) CHECK(g[i] == Approx(ga[i]).epsilon(1e-14));
  const int xaN = 4 * 4, xb0 = na;  // x_N of phase a, x_0 of phase b
  const std::size_t r0 = static_cast<std::size_t>(phased->linkage_row_offset());
  for (int i = 0; i < 3; ++i)
    CHECK(g[r0 + static_cast<std::size_t>(i)] ==
          Approx(z[static_cast<std::size_t>(xb0 + i)] - z[static_cast<std::size_t>(xaN + i)]));
  // Trajectories: phase b starts where phase a ends (T of a = z[na - 1]).
  const auto parts = phased->phase_trajectories(z);
  CHECK(parts[0].time.front() == 0.0);
  CHECK(parts[1].time.front() == Approx(z[static_cast<std::size_t>(na - 1)]));
  CHECK(parts[1].time.back() == Approx(z[static_cast<std::size_t>(na - 1)] + 0.5));
  const auto joined = disc->trajectories(z);
  CHECK(joined.time.size() == 5 + 4);
  CHECK(joined.u.cols() == 8);
  CHECK(std::isnan(joined.u(0, 4)));  // the final node of phase a has no control
  CHECK(joined.parameter_names == std::vector<std::string>{"a.T"});
  const auto summary = run::phase_summary(*disc);
  CHECK(summary["phases"][1]["variables"] == nb);
  CHECK(summary["linkage_rows"] == 3);
  CHECK(run::phase_summary(*da).empty());  // a single-phase discretization
}

TEST_CASE("phases: jumps, constraints, chosen continuity and time chaining", "[phases]") {
  const run::Setup s = from_text(std::string(two_phases) + R"(
linkage:
  - between: [a, b]
    continuity: [x]
    constants: {drop: 0.25}
    jump: {v: v - drop}
    constraints:
      - next.y <= prev.y
      - {formula: next.y - y, lower: -1, upper: 0}
)");
  auto disc = run::transcribe(s);
  const auto fams = disc->nlp().families();
  std::vector<std::string> names;
  for (const auto& f : fams) names.push_back(f.name);
  CHECK(std::find(names.begin(), names.end(), "a>b.continuity") != names.end());
  CHECK(fams[fams.size() - 3].rows == 1);  // continuity: x only
  CHECK(fams[fams.size() - 2].name == "a>b.jump");
  CHECK(fams.back().name == "a>b.constraint");
  CHECK(fams.back().rows == 2);
  // The jump row is v_b,0 - (v_a,N - 0.25) at row 1 of the linkage.
  auto* phased = dynamic_cast<run::PhasedDiscretization*>(disc.get());
  std::vector<double> z(static_cast<std::size_t>(disc->nlp().n_var()), 0.0);
  const int na = phased->parts()[1].var_offset;
  z[16 + 2] = 1.5;                            // v of phase a at its final node
  z[static_cast<std::size_t>(na + 2)] = 1.0;  // v of phase b at its first node
  std::vector<double> g(static_cast<std::size_t>(disc->nlp().n_con()));
  REQUIRE(disc->nlp().eval_g(z, g));
  CHECK(g[static_cast<std::size_t>(phased->linkage_row_offset() + 1)] == Approx(1.0 - 1.25));

  // A fixed start after a phase of free duration: a row makes the duration meet it.
  const run::Setup c = from_text(std::string(two_phases)
                                     .replace(std::string(two_phases).find("  - name: b\n"), 12,
                                              "  - name: b\n    start: 0.7\n"));
  REQUIRE(c.phased->chains.size() == 1);
  CHECK(c.phased->chains[0].duration == Approx(0.7));
  auto dc = run::transcribe(c);
  CHECK(dc->nlp().families().back().name == "time.chain");
  CHECK(dc->nlp().n_con() == run::transcribe(from_text(two_phases))->nlp().n_con() + 1);
}

TEST_CASE("phases: a formula parameter is shared by continuity; per-interval durations chain",
          "[phases]") {
  const run::Setup s = from_text(R"(
phases:
  - name: a
    model: &m
      plugin: formula
      options:
        states: {x: {}}
        parameters: {k: {lower: 0, upper: 2, guess: 1}}
        controls: {u: {}}
        dynamics: {x: k*u}
    horizon: {intervals: 3, time: per_interval, dt_bounds: [0.1, 0.5]}
    transcription: {plugin: multiple_shooting}
    integrator: {plugin: rk4}
  - name: b
    start: 1.0
    model: *m
    horizon: {intervals: 2, time: fixed, T: 1.0}
    transcription: {plugin: trapezoidal}
)");
  auto disc = run::transcribe(s);
  const auto fams = disc->nlp().families();
  REQUIRE(fams.size() >= 2);
  CHECK(fams[fams.size() - 2].name == "a>b.continuity");
  CHECK(fams[fams.size() - 2].rows == 2);  // x and the parameter k
  CHECK(fams.back().name == "time.chain");
  // The chain row: dt_0 + dt_1 + dt_2 = 1 (phase b starts at 1.0).
  std::vector<double> z(static_cast<std::size_t>(disc->nlp().n_var()), 0.0);
  for (int k = 0; k < 3; ++k) z[static_cast<std::size_t>(k * 4 + 3)] = 0.2 + 0.1 * k;  // [x k u dt]
  std::vector<double> g(static_cast<std::size_t>(disc->nlp().n_con())), gl(g.size()), gu(g.size()),
      xl(z.size()), xu(z.size());
  REQUIRE(disc->nlp().eval_g(z, g));
  disc->nlp().bounds(xl, xu, gl, gu);
  CHECK(g.back() == Approx(0.9));
  CHECK(gl.back() == 1.0);
  CHECK(gu.back() == 1.0);
  const auto parts = dynamic_cast<run::PhasedDiscretization&>(*disc).phase_trajectories(z);
  CHECK(parts[1].time.front() == Approx(0.9));  // where phase a ends at this z
}

TEST_CASE("phases: bad input names the file, line and key", "[phases]") {
  auto e = error_of(std::string(two_phases) + "linkage:\n  - between: [a, c]\n");
  CHECK(e.file() == "phased.yaml");
  CHECK(e.key() == "linkage[0].between");
  CHECK_THAT(e.message(), Contains("no phase is named 'c'; the phases are a, b"));
  e = error_of(std::string(two_phases) + "linkage:\n  - between: [b, a]\n");
  CHECK_THAT(e.message(), Contains("not consecutive"));
  e = error_of(std::string(two_phases) + "linkage:\n  - between: [a, b]\n    jump: {m: v}\n");
  CHECK(e.key() == "linkage[0].jump.m");
  CHECK_THAT(e.message(), Contains("'m' is not a state of phase 'b' (its states: x, y, v)"));
  e = error_of(std::string(two_phases) +
               "linkage:\n  - between: [a, b]\n    constraints: [next.v >= speed]\n");
  CHECK(e.line() == 14);
  CHECK_THAT(e.message(), Contains("unknown symbol 'speed'") && Contains("prev.NAME"));
  e = error_of(std::string(two_phases) +
               "linkage:\n  - between: [a, b]\n    jump: {v: v}\n    continuity: [v]\n");
  CHECK_THAT(e.message(), Contains("has a jump"));
  e = error_of(std::string(two_phases) + "model: {plugin: brachistochrone}\n");
  CHECK(e.key() == "model");
  CHECK_THAT(e.message(), Contains("in each phase"));
  e = error_of("phases: []\n");
  CHECK_THAT(e.message(), Contains("an empty list"));
  // Times: phase b may start only within phase a's duration bounds [0.1, 1].
  std::string late(two_phases);
  late.replace(late.find("  - name: b\n"), 12, "  - name: b\n    start: 1.5\n");
  e = error_of(late);
  CHECK(e.key() == "phases[1].start");
  CHECK_THAT(e.message(), Contains("cannot chain") && Contains("lasts T in [0.1, 1"));
  // A phase's own mistake is under its key.
  std::string bad(two_phases);
  bad.replace(bad.find("intervals: 3"), 12, "intervals: 0");
  e = error_of(bad);
  CHECK(e.key() == "phases[1].horizon.intervals");
  bad = two_phases;
  bad.replace(bad.find("name: b"), 7, "name: a");
  CHECK_THAT(error_of(bad).message(), Contains("a second phase named 'a'"));
}

TEST_CASE("phases: a single-phase config is unchanged", "[phases]") {
  const run::Setup s = load("benchmarks/problems/brachistochrone.yaml");
  CHECK(!s.phased);
  auto a = run::transcribe(s);
  auto b = s.transcription->transcribe(*s.problem, s.integrator);
  CHECK(a->nlp().n_var() == b->nlp().n_var());
  CHECK(a->nlp().n_con() == b->nlp().n_con());
  CHECK(dynamic_cast<run::PhasedDiscretization*>(a.get()) == nullptr);
}

#ifdef BELAY_TEST_HAVE_IPOPT
namespace {
struct Solved {
  run::Setup setup;
  std::unique_ptr<belay::ocp::Discretization> disc;
  nlp::Result result;
};
Solved solve(const std::string& file) {
  Solved s{load(file, {"solver.options={tol: 1.0e-8, print_level: 0, sb: 'yes'}"}), nullptr, {}};
  s.disc = run::transcribe(s.setup);
  s.result = s.setup.solver->solve(s.disc->nlp());
  return s;
}
}  // namespace

TEST_CASE("phases: the brachistochrone in two phases (shooting + RK4, then Radau) reaches T*",
          "[phases][ipopt]") {
  const Solved r = solve("examples/phases/brachistochrone.yaml");
  REQUIRE(r.result.stats.success);
  CHECK(r.setup.plugins[2].name == "multiple_shooting");
  const auto t = r.disc->trajectories(r.result.solution.x);
  INFO("T = " << t.time.back() << ", second phase " << r.result.stats.objective);
  CHECK(t.time.back() == Approx(1.8016).margin(1e-3));
  CHECK(0.9 + r.result.stats.objective == Approx(1.8016).margin(1e-3));
  // The end point and the continuity at the linkage.
  CHECK(t.x(0, t.x.cols() - 1) == Approx(10).margin(1e-8));
  CHECK(t.x(1, t.x.cols() - 1) == Approx(5).margin(1e-8));
  CHECK(t.x(2, 20) == Approx(t.x(2, 21)).margin(1e-8));  // v: a's final node, b's first
}

TEST_CASE("phases: the Goddard rocket in three phases reaches the single-phase altitude",
          "[phases][ipopt]") {
  // The single-phase value: COPS 3.0 (Dolan, More and Munson 2004), h(tf) = 1.01283.
  const Solved r = solve("examples/phases/goddard.yaml");
  REQUIRE(r.result.stats.success);
  const auto* phased = dynamic_cast<run::PhasedDiscretization*>(r.disc.get());
  const auto parts = phased->phase_trajectories(r.result.solution.x);
  REQUIRE(parts.size() == 3);
  const double h = parts[2].x(0, parts[2].x.cols() - 1);
  INFO("h(tf) = " << h << "; phases end at " << parts[0].time.back() << ", " << parts[1].time.back()
                  << ", " << parts[2].time.back());
  CHECK(h == Approx(1.01283).margin(5e-5));
  CHECK(-r.result.stats.objective == Approx(h).epsilon(1e-12));
  CHECK(parts[0].u(0, 0) == 3.5);                        // full thrust
  CHECK(std::abs(parts[2].u(0, 0)) < 1e-12);             // coast
  CHECK(parts[1].time.front() == parts[0].time.back());  // the phases chain in time
}

TEST_CASE("phases: a two-stage rocket drops its tank at the linkage; its result replays",
          "[phases][ipopt]") {
  const Solved r = solve("examples/phases/two_stage.yaml");
  REQUIRE(r.result.stats.success);
  const auto* phased = dynamic_cast<run::PhasedDiscretization*>(r.disc.get());
  const auto parts = phased->phase_trajectories(r.result.solution.x);
  const double m_before = parts[0].x(2, parts[0].x.cols() - 1), m_after = parts[1].x(2, 0);
  CHECK(m_before == Approx(0.75).margin(1e-8));
  CHECK(m_after == Approx(m_before - 0.1).margin(1e-8));
  CHECK(parts[1].x(0, 0) == Approx(parts[0].x(0, parts[0].x.cols() - 1)).margin(1e-8));

  // result.json: one block per phase; replayed from its own config on every row, linkage too.
  const auto dir = std::filesystem::temp_directory_path() / "belay_test_phases";
  std::filesystem::remove_all(dir);
  run::write_result(dir, r.setup, *r.disc, r.result);
  nlohmann::json j;
  std::ifstream(dir / "result.json") >> j;
  REQUIRE(j["phases"].size() == 2);
  CHECK(j["phases"][0]["name"] == "first_stage");
  CHECK(j["phases"][1]["time"][0].get<double>() ==
        Approx(j["phases"][0]["time"].back().get<double>()));
  CHECK(j["phases"][1]["states"]["m"][0].get<double>() == Approx(0.65).margin(1e-8));
  CHECK(j["linkage"]["rows"] == 3);
  CHECK(std::filesystem::exists(dir / "states_second_stage.csv"));
  const run::Setup again = run::setup_from_result(j, registry());
  REQUIRE(again.phased);
  auto disc = run::transcribe(again);
  std::vector<double> z = j["decision_vector"].get<std::vector<double>>();
  std::vector<double> lg = j["multipliers"]["constraints"].get<std::vector<double>>();
  std::vector<double> lx = j["multipliers"]["bounds"].get<std::vector<double>>();
  const run::ReplayReport rep = run::replay(disc->nlp(), z, lg, lx);
  bool saw_jump = false;
  for (const auto& f : rep.families) {
    INFO(f.family << ": " << f.max_violation);
    CHECK(f.max_violation <= 1e-8);
    saw_jump = saw_jump || f.family == "first_stage>second_stage.jump";
  }
  CHECK(saw_jump);
  CHECK(rep.within(1e-8));
  CHECK(rep.objective == Approx(r.result.stats.objective).epsilon(1e-12));
  // A warm start from it: the same variables, and the solve starts at the optimum.
  const nlp::Point w = run::warm_start_from(j, disc->nlp(), false);
  CHECK(w.x.size() == z.size());
  std::filesystem::remove_all(dir);
}
#endif

TEST_CASE("phases: guess.fit_controls fits the phases that ask for it, named", "[phases][guess]") {
  std::string yaml = two_phases;
  yaml += "    guess: {fit_controls: true}\n";  // phase b only
  const run::Setup s = from_text(yaml);
  CHECK_FALSE(s.phased->phases[0].setup.fit_controls);
  CHECK(s.phased->phases[1].setup.fit_controls);
  std::vector<run::GuessFit> fits;
  auto disc = run::transcribe(s, &fits);
  REQUIRE(fits.size() == 1);
  CHECK(fits[0].phase == "b");
  CHECK(fits[0].report.stages == 3);
  CHECK(fits[0].report.sum_squares_after <= fits[0].report.sum_squares_before);
}
