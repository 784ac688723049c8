// The stage structure of real problems: B1-B4 and the rappelling jump, from their configs, under
// every transcription. The stage blocks must be exactly the flat NLP (values, Jacobian, Hessian to
// round-off at points near the guess), every variable and row must belong to one stage, the
// dynamics form must be the transcription's, and a problem whose rows do not fit says why.
#include <belay/plugin.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "belay/nlp/stage_structure.hpp"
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
