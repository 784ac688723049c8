// The stage structure of real problems: B1-B4 and the rappelling jump, from their configs, under
// every transcription. The stage blocks must be exactly the flat NLP (values, Jacobian, Hessian to
// round-off at points near the guess), every variable and row must belong to one stage, the
// dynamics form must be the transcription's, and a problem whose rows do not fit says why.
#include <belay/plugin.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "belay/nlp/stage_structure.hpp"
#include "belay/run/guess_fit.hpp"
#include "belay/run/phases.hpp"
#include "belay/run/setup.hpp"

using namespace belay;

namespace {

plugin::Registry& registry() {
  static plugin::Registry r(plugin::SearchOptions::only({BELAY_TEST_PLUGIN_DIR}));
  return r;
}

struct Loaded {
  run::Setup setup;
  std::unique_ptr<ocp::Discretization> disc;
};

Loaded load(const std::string& file, const std::vector<std::string>& sets = {}) {
  Loaded l{run::load_setup(std::string(BELAY_TEST_SOURCE_DIR) + "/" + file, sets, registry()), {}};
  l.disc = l.setup.transcription->transcribe(*l.setup.problem, l.setup.integrator);
  return l;
}

// The guess moved by up to 5 % of each variable's scale, kept inside its bounds (a dt or T must
// stay positive, a quaternion near unit).
std::vector<double> near_guess(nlp::Problem& nlp, unsigned seed) {
  const int n = nlp.n_var(), m = nlp.n_con();
  std::vector<double> x(static_cast<std::size_t>(n)), lb(x), ub(x), gl(static_cast<std::size_t>(m)),
      gu(gl);
  nlp.initial_guess(x);
  nlp.bounds(lb, ub, gl, gu);
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> d(-0.05, 0.05);
  for (int i = 0; i < n; ++i) {
    auto& v = x[static_cast<std::size_t>(i)];
    v += d(gen) * (1 + std::abs(v));
    v = std::clamp(v, lb[static_cast<std::size_t>(i)], ub[static_cast<std::size_t>(i)]);
  }
  return x;
}

void check_exact(const std::string& file, const std::vector<std::string>& sets, bool explicit_dyn) {
  INFO(file << (sets.empty() ? "" : " with " + sets.front()));
  Loaded l = load(file, sets);
  nlp::StagedProblem& nlp = l.disc->nlp();
  nlp::StageStructure* ss = nlp.stage_structure();
  INFO(nlp.stage_structure_error());
  REQUIRE(ss != nullptr);
  CHECK(ss->n_stages() == l.setup.problem->horizon().intervals + 1);
  CHECK(ss->explicit_dynamics() == explicit_dyn);
  CHECK(ss->parameters().size == l.setup.problem->parameters().size());
  for (unsigned seed : {1u, 2u}) {
    const auto x = near_guess(nlp, seed);
    std::vector<double> lambda(static_cast<std::size_t>(nlp.n_con()));
    std::mt19937 gen(seed + 100);
    std::uniform_real_distribution<double> d(-1, 1);
    for (double& v : lambda) v = d(gen);
    const auto c = nlp::compare_stage_structure(nlp, x, 0.5, lambda);
    INFO("cost " << c.cost << ", gradient " << c.gradient << ", g " << c.g << ", jacobian "
                 << c.jacobian << ", hessian " << c.hessian);
    for (const auto& note : c.notes) INFO(note);
    CHECK(c.partition);
    CHECK(c.notes.empty());
    // Sums of the same terms in another order: round-off of values up to ~1e4.
    CHECK(c.max_error() < 1e-9);
  }
}

}  // namespace

TEST_CASE("stage structure of B1-B4 under every transcription", "[stages][transcription]") {
  check_exact("benchmarks/problems/cart_pole.yaml", {}, true);
  check_exact("benchmarks/problems/cart_pole_hs.yaml", {}, false);
  check_exact("benchmarks/problems/cart_pole_radau3.yaml", {}, false);
  check_exact("benchmarks/problems/cart_pole.yaml", {"transcription.plugin=trapezoidal"}, false);
  check_exact("benchmarks/problems/van_der_pol.yaml", {}, true);
  check_exact("benchmarks/problems/van_der_pol_cvodes.yaml", {}, true);  // no Hessian
  check_exact("benchmarks/problems/brachistochrone.yaml", {}, true);     // free T: a parameter
  check_exact("benchmarks/problems/brachistochrone.yaml",
              {"transcription={plugin: direct_collocation, options: {method: radau, degree: 3}}"},
              false);
  check_exact("benchmarks/problems/hanging_chain_n1.yaml", {}, true);
  check_exact("benchmarks/problems/hanging_chain_n16.yaml", {}, true);
}

TEST_CASE("stage structure of the rappelling jump", "[stages][rope_biped]") {
  // The improved jump (the main job's) and the paper's formulation: per-interval dt.
  check_exact("examples/rappelling/jump_improved.yaml", {}, true);
  check_exact("examples/rappelling/jump.yaml", {}, true);
  Loaded l = load("examples/rappelling/jump_improved.yaml");
  const nlp::StageStructure* ss = l.disc->nlp().stage_structure();
  REQUIRE(ss != nullptr);
  CHECK(ss->n_stages() == 100);  // 99 intervals
  const nlp::StageInfo& s = ss->stage(10);
  CHECK(s.x.size == 33);
  CHECK(s.u.size == 26);  // 25 controls and dt
  CHECK(s.dynamics_rows.size() == 33);
  CHECK(ss->stage(99).u.size == 0);
  // The orientation as r[0..2] (orientation: mrp): one state and one dynamics row fewer.
  check_exact("tests/cli/data/mini_jump_mrp.yaml", {}, true);
  Loaded m = load("tests/cli/data/mini_jump_mrp.yaml");
  const nlp::StageStructure* sm = m.disc->nlp().stage_structure();
  REQUIRE(sm != nullptr);
  CHECK(sm->stage(1).x.size == 32);
  CHECK(sm->stage(1).dynamics_rows.size() == 32);
}

TEST_CASE("stage structure: dt_per_action rows couple stages and are named",
          "[stages][rope_biped]") {
  Loaded l = load("examples/rappelling/jump_improved.yaml", {"horizon.dt_per_action=true"});
  CHECK(l.disc->nlp().stage_structure() == nullptr);
  CHECK_THAT(l.disc->nlp().stage_structure_error(),
             Catch::Matchers::Contains("dt_per_action") &&
                 Catch::Matchers::Contains("only dynamics rows may couple"));
}

TEST_CASE("a Lie-group model under collocation is refused at the transcription option",
          "[stages][rope_biped]") {
  for (const char* t : {"direct_collocation", "trapezoidal"}) {
    INFO(t);
    try {
      (void)run::load_setup(
          std::string(BELAY_TEST_SOURCE_DIR) + "/examples/rappelling/jump_improved.yaml",
          {"model.options.integration=lie_group", std::string("transcription.plugin=") + t},
          registry());
      FAIL("no error");
    } catch (const config::ConfigError& e) {
      CHECK(e.key() == "transcription.plugin");
      CHECK_THAT(std::string(e.what()),
                 Catch::Matchers::Contains("Lie-group") && Catch::Matchers::Contains(t));
    }
  }
  // Multiple shooting honours it: the same model transcribes.
  Loaded l =
      load("examples/rappelling/jump_improved.yaml", {"model.options.integration=lie_group"});
  CHECK(l.disc->nlp().stage_structure() != nullptr);
}

namespace {

// The largest miss of any row at x, from the flat NLP (the fit computes it from the stage view).
double flat_max_miss(nlp::Problem& nlp, const std::vector<double>& x) {
  const int n = nlp.n_var(), m = nlp.n_con();
  std::vector<double> lb(static_cast<std::size_t>(n)), ub(lb), gl(static_cast<std::size_t>(m)),
      gu(gl), g(gl);
  nlp.bounds(lb, ub, gl, gu);
  REQUIRE(nlp.eval_g(x, g));
  double worst = 0;
  for (std::size_t i = 0; i < g.size(); ++i)
    worst = std::max(worst, std::max(gl[i] - g[i], g[i] - gu[i]));
  return worst;
}

std::vector<double> guess_of(nlp::Problem& nlp) {
  std::vector<double> x(static_cast<std::size_t>(nlp.n_var()));
  nlp.initial_guess(x);
  return x;
}

// The fitted guess against the plain one: which blocks moved (names' prefix -> any entry moved),
// with dt (the entry after the model's controls in u_k) counted apart.
struct Moved {
  bool states = false, controls = false, dt = false, inner = false, parameters = false;
};
Moved compare_guesses(const nlp::Problem& nlp, const std::vector<double>& a,
                      const std::vector<double>& b, int nu_model) {
  Moved mv;
  for (const nlp::Block& blk : nlp.variable_blocks())
    for (int i = 0; i < blk.size; ++i) {
      const auto j = static_cast<std::size_t>(blk.offset + i);
      if (a[j] == b[j]) continue;
      if (blk.name.starts_with("x_")) mv.states = true;
      if (blk.name.starts_with("u_")) (i < nu_model ? mv.controls : mv.dt) = true;
      if (blk.name.starts_with("c_")) mv.inner = true;
      if (blk.name == "p") mv.parameters = true;
    }
  return mv;
}

}  // namespace

TEST_CASE("guess.fit_controls: the rappelling jump's controls fitted, states and dt held",
          "[guess][rope_biped]") {
  const std::string file = "examples/rappelling/jump_improved.yaml";
  Loaded plain = load(file);
  const std::vector<double> x_plain = guess_of(plain.disc->nlp());
  run::Setup s = run::load_setup(std::string(BELAY_TEST_SOURCE_DIR) + "/" + file,
                                 {"guess.fit_controls=true"}, registry());
  CHECK(s.fit_controls);
  std::vector<run::GuessFit> fits;
  auto disc = run::transcribe(s, &fits);
  REQUIRE(fits.size() == 1);
  const nlp::ControlFitReport& r = fits[0].report;
  CHECK(fits[0].phase.empty());
  CHECK(r.stages == 99);
  const std::vector<double> x_fit = guess_of(disc->nlp());
  // The report's misses are the flat NLP's at the two guesses.
  CHECK(r.max_miss_before == Approx(flat_max_miss(plain.disc->nlp(), x_plain)).epsilon(1e-12));
  CHECK(r.max_miss_after == Approx(flat_max_miss(disc->nlp(), x_fit)).epsilon(1e-12));
  // The guess's free fall (a_z = -9.8, no forces) misses the base's vertical under-actuation row
  // by 62 kg x 0.01 m/s^2 = 0.62 N and each continuity row by 9.8 dt_min; hanging on the rope
  // with the feet on the wall misses much less (measured 0.049).
  CHECK(r.max_miss_before == Approx(62 * (9.81 - 9.8)).epsilon(1e-9));
  CHECK(r.max_miss_after < 0.2 * r.max_miss_before);
  CHECK(r.sum_squares_after < 0.05 * r.sum_squares_before);
  const Moved mv = compare_guesses(disc->nlp(), x_plain, x_fit, s.problem->controls().size());
  CHECK(mv.controls);
  CHECK_FALSE(mv.states);
  CHECK_FALSE(mv.dt);
  CHECK_FALSE(mv.parameters);
}

TEST_CASE("guess.fit_controls under collocation moves the inner points, not T",
          "[guess][transcription]") {
  const std::vector<std::string> sets{
      "transcription={plugin: direct_collocation, options: {method: radau, degree: 3}}"};
  const std::string file =
      std::string(BELAY_TEST_SOURCE_DIR) + "/benchmarks/problems/brachistochrone.yaml";
  run::Setup plain = run::load_setup(file, sets, registry());
  auto d0 = run::transcribe(plain);
  std::vector<std::string> fit_sets = sets;
  fit_sets.push_back("guess.fit_controls=true");
  run::Setup s = run::load_setup(file, fit_sets, registry());
  std::vector<run::GuessFit> fits;
  auto d1 = run::transcribe(s, &fits);
  REQUIRE(fits.size() == 1);
  const std::vector<double> a = guess_of(d0->nlp()), b = guess_of(d1->nlp());
  const Moved mv = compare_guesses(d1->nlp(), a, b, s.problem->controls().size());
  CHECK(mv.inner);
  CHECK_FALSE(mv.states);
  CHECK_FALSE(mv.parameters);  // the free horizon
  CHECK(fits[0].report.sum_squares_after < fits[0].report.sum_squares_before);
  CHECK(fits[0].report.max_miss_after == Approx(flat_max_miss(d1->nlp(), b)).epsilon(1e-12));
}

TEST_CASE("guess.fit_controls is refused on a problem without stage structure, saying why",
          "[guess][rope_biped]") {
  CHECK_THROWS_WITH(
      run::load_setup(
          std::string(BELAY_TEST_SOURCE_DIR) + "/examples/rappelling/jump_improved.yaml",
          {"guess.fit_margin=0.1"}, registry()),
      Catch::Matchers::Contains("fit_margin") && Catch::Matchers::Contains("needs fit_controls"));
  run::Setup s = run::load_setup(
      std::string(BELAY_TEST_SOURCE_DIR) + "/examples/rappelling/jump_improved.yaml",
      {"guess.fit_controls=true", "horizon.dt_per_action=true"}, registry());
  CHECK_THROWS_WITH(run::transcribe(s), Catch::Matchers::Contains("guess.fit_controls") &&
                                            Catch::Matchers::Contains("stage structure") &&
                                            Catch::Matchers::Contains("dt_per_action"));
}
