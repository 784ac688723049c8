// The riccati interior-point solver against Ipopt on the same NLPs: B1 (cart-pole), B2 (Van der
// Pol), B3 (brachistochrone, free T) and B4 (hanging chain) from their configs. Ipopt is the
// reference: the same algorithm, so the same status, objective within 1e-6 relative, solution
// within 1e-5, and a number of iterations within 20 %. Also its options, its refusals, the dense
// KKT solver giving the same iterates, warm starts and the iteration callback.
#include <belay/plugin.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <utility>

#include "belay/ipopt/solver.hpp"
#include "belay/nlp/stage_structure.hpp"
#include "belay/riccati/solver.hpp"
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
  nlp::Problem& nlp() { return disc->nlp(); }
};

Loaded load(const std::string& file, const std::vector<std::string>& sets = {}) {
  Loaded l{run::load_setup(std::string(BELAY_TEST_SOURCE_DIR) + "/" + file, sets, registry()), {}};
  l.disc = l.setup.transcription->transcribe(*l.setup.problem, l.setup.integrator);
  return l;
}

nlp::Result solve_riccati(nlp::Problem& p, nlp::OptionMap extra = {}) {
  nlp::OptionMap o{{"tol", 1e-8}, {"print_level", 0L}};
  for (auto& [k, v] : extra) o[k] = v;
  riccati::InteriorPoint s(o);
  return s.solve(p);
}

nlp::Result solve_ipopt(nlp::Problem& p) {
  ipopt::IpoptSolver s({{"tol", 1e-8}, {"print_level", 0L}});
  return s.solve(p);
}

// Ipopt's result and the riccati solver's with the same options.
std::pair<nlp::Result, nlp::Result> solve_both(nlp::Problem& p, const nlp::OptionMap& o) {
  ipopt::IpoptSolver ipopt(o);
  nlp::Result ip = ipopt.solve(p);
  riccati::InteriorPoint ric(o);
  return {std::move(ip), ric.solve(p)};
}

// |a - b| / |b| in the 2-norm.
double rel_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    num += std::pow(a[i] - b[i], 2);
    den += std::pow(b[i], 2);
  }
  return std::sqrt(num / den);
}

double max_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// Returns the riccati solver's result, for further checks.
nlp::Result compare_with_ipopt(const std::string& file, const std::vector<std::string>& sets = {},
                               const nlp::OptionMap& riccati_options = {}) {
  INFO(file);
  Loaded l = load(file, sets);
  const nlp::Result ip = solve_ipopt(l.nlp());
  const nlp::Result rc = solve_riccati(l.nlp(), riccati_options);
  INFO("ipopt: " << ip.stats.status << " " << ip.stats.iterations
                 << " it, f = " << ip.stats.objective << "; riccati: " << rc.stats.status << " "
                 << rc.stats.iterations << " it, f = " << rc.stats.objective);
  REQUIRE(ip.stats.status == "Solve_Succeeded");
  CHECK(rc.stats.status == ip.stats.status);
  CHECK(std::abs(rc.stats.objective - ip.stats.objective) <=
        1e-6 * std::max(1.0, std::abs(ip.stats.objective)));
  CHECK(max_diff(rc.solution.x, ip.solution.x) <= 1e-5);
  CHECK(rc.stats.constraint_violation <= 1e-8);
  CHECK(std::abs(rc.stats.iterations - ip.stats.iterations) <= 0.2 * ip.stats.iterations + 1);
  // Multipliers in nlp::Point's convention: the same as Ipopt's at the same solution.
  CHECK(max_diff(rc.solution.lam_g, ip.solution.lam_g) <=
        1e-4 * (1 + *std::max_element(ip.solution.lam_g.begin(), ip.solution.lam_g.end())));
  return rc;
}

}  // namespace

TEST_CASE("riccati solver: options are checked like a backend's", "[riccati][options]") {
  riccati::InteriorPoint s;
  CHECK(std::get<double>(s.options().at("tol")) == 1e-8);
  CHECK_THROWS_WITH(s.set_option("tolerance", 1e-6),
                    Catch::Contains("unknown riccati option 'tolerance'"));
  CHECK_THROWS_WITH(s.set_option("max_iter", std::string("many")),
                    Catch::Contains("expects an integer"));
  CHECK_THROWS_WITH(s.set_option("kkt_solver", std::string("mumps")),
                    Catch::Contains("'riccati', 'dense'"));
  CHECK_THROWS_WITH(s.set_option("equality_rows", std::string("soft")),
                    Catch::Contains("'hard', 'augmented', 'auto'"));
  CHECK_THROWS_AS(s.set_option("augmented_delta", -1.0), nlp::OptionError);
  CHECK_THROWS_AS(s.set_option("mu_linear_decrease_factor", 2.0), nlp::OptionError);
  s.set_option("max_iter", 10.0);  // an integral real for an integer
  CHECK(std::get<long>(s.options().at("max_iter")) == 10);
  const config::Schema schema = riccati::InteriorPoint::schema();
  CHECK(schema.find("mu_init") != nullptr);
}

TEST_CASE("riccati solver: problems it cannot solve are refused with the reason",
          "[riccati][refuse]") {
  // Collocation: implicit dynamics.
  Loaded l = load("benchmarks/problems/cart_pole_hs.yaml");
  REQUIRE(l.nlp().stage_structure() != nullptr);
  CHECK_THROWS_WITH(solve_riccati(l.nlp()), Catch::Contains("explicit dynamics"));
}

TEST_CASE("riccati solver: B1 cart-pole as Ipopt solves it", "[riccati][B1]") {
  compare_with_ipopt("benchmarks/problems/cart_pole_n25.yaml");
  compare_with_ipopt("benchmarks/problems/cart_pole.yaml");
}

TEST_CASE("riccati solver: B1 at N = 3200, its final state a border or refined",
          "[riccati][B1][border]") {
  // Pushed back through the dynamics, the cart-pole's fixed final state is eliminated through
  // pivots of order dt^3 and the multipliers lose digits: without refinement the last
  // iterations stall on the dual infeasibility (28 iterations to the acceptable level against
  // Ipopt's 14 to tol). As a border (what terminal_rows: auto chooses here) the iterates are
  // Ipopt's without refinement; pushed back, refinement (either method) gives them back.
  const std::vector<std::string> n3200 = {"horizon.intervals=3200"};
  const nlp::Result border = compare_with_ipopt("benchmarks/problems/cart_pole.yaml", n3200);
  Loaded l = load("benchmarks/problems/cart_pole.yaml", n3200);
  const nlp::OptionMap unrefined{{"max_refinement_steps", 0L}};
  const nlp::Result border_raw = solve_riccati(l.nlp(), unrefined);
  nlp::OptionMap push_raw_o = unrefined;
  push_raw_o["terminal_rows"] = std::string("push");
  const nlp::Result push_raw = solve_riccati(l.nlp(), push_raw_o);
  INFO("border " << border.stats.iterations << " it (unrefined " << border_raw.stats.iterations
                 << "), push unrefined " << push_raw.stats.iterations << " it");
  CHECK(border.stats.status == "Solve_Succeeded");
  CHECK(border_raw.stats.iterations == border.stats.iterations);
  CHECK(push_raw.stats.status != "Maximum_Iterations_Exceeded");  // it gets there, late
  CHECK(std::abs(push_raw.stats.objective - border.stats.objective) <=
        1e-6 * std::abs(border.stats.objective));
  CHECK(push_raw.stats.iterations >= border.stats.iterations + 5);
  for (const char* method : {"gmres", "richardson"}) {
    const nlp::Result push = solve_riccati(l.nlp(), {{"terminal_rows", std::string("push")},
                                                     {"refinement_method", std::string(method)}});
    INFO("push, refinement_method " << method << ": " << push.stats.status << " "
                                    << push.stats.iterations << " it");
    CHECK(push.stats.status == "Solve_Succeeded");
    CHECK(push.stats.iterations == border.stats.iterations);
    CHECK(std::abs(push.stats.objective - border.stats.objective) <=
          1e-9 * std::abs(border.stats.objective));
  }
}

TEST_CASE(
    "riccati solver: terminal_rows auto pushes the last stage's rows back only where the "
    "stage before eliminates them",
    "[riccati][border]") {
  // The decision is made once, at the first system, and the iterates are then those of the mode
  // chosen, bit for bit. The cart-pole's final state reaches its one control only through
  // several integrations: a border. The chain's end point is moved by its three controls
  // directly: pushed back (cheaper: no border sweeps).
  auto same_as = [](const std::string& file, const std::string& mode) {
    INFO(file << " should run as terminal_rows: " << mode);
    Loaded l = load(file);
    const nlp::Result a = solve_riccati(l.nlp());
    const nlp::Result m = solve_riccati(l.nlp(), {{"terminal_rows", mode}});
    const nlp::Result other = solve_riccati(
        l.nlp(), {{"terminal_rows", std::string(mode == "push" ? "border" : "push")}});
    CHECK(a.stats.status == "Solve_Succeeded");
    CHECK(a.stats.iterations == m.stats.iterations);
    CHECK(max_diff(a.solution.x, m.solution.x) == 0.0);
    // The other mode is a different computation (the test would not tell them apart otherwise).
    CHECK(max_diff(a.solution.x, other.solution.x) > 0.0);
  };
  same_as("benchmarks/problems/cart_pole.yaml", "border");
  same_as("benchmarks/problems/hanging_chain_n4.yaml", "push");
}

TEST_CASE("riccati solver: B2 Van der Pol and B3 brachistochrone", "[riccati][B2][B3]") {
  compare_with_ipopt("benchmarks/problems/van_der_pol.yaml");
  compare_with_ipopt("benchmarks/problems/brachistochrone.yaml");
  Loaded l = load("benchmarks/problems/brachistochrone.yaml");
  const nlp::Result r = solve_riccati(l.nlp());
  const double T = r.solution.x.back();  // the free horizon is the last variable
  CHECK(std::abs(T - 1.8016) < 1e-3);
}

TEST_CASE("riccati solver: B4 hanging chain", "[riccati][B4]") {
  compare_with_ipopt("benchmarks/problems/hanging_chain_n1.yaml");
  compare_with_ipopt("benchmarks/problems/hanging_chain_n4.yaml");
}

TEST_CASE("riccati solver: a coarser refinement_tol keeps Ipopt's iterates",
          "[riccati][refinement]") {
  // Stopping the refinement once a solve is good to 1e-10 (instead of correcting it towards
  // 1e-15) saves a sweep and a residual per solve; the steps stay accurate enough for the same
  // path. A minimum larger than the maximum is refused at the solve.
  const nlp::OptionMap coarse{{"refinement_tol", 1e-10}};
  compare_with_ipopt("benchmarks/problems/cart_pole_n25.yaml", {}, coarse);
  compare_with_ipopt("benchmarks/problems/hanging_chain_n4.yaml", {}, coarse);
  const nlp::OptionMap forced{{"min_refinement_steps", 2L}, {"refinement_tol", 1e-10}};
  compare_with_ipopt("benchmarks/problems/van_der_pol.yaml", {}, forced);
  Loaded l = load("benchmarks/problems/van_der_pol.yaml");
  CHECK_THROWS_WITH(
      solve_riccati(l.nlp(), {{"min_refinement_steps", 5L}, {"max_refinement_steps", 2L}}),
      Catch::Contains("min_refinement_steps") &&
          Catch::Contains("larger than max_refinement_steps (2)"));
}

TEST_CASE("riccati solver: both refinement methods keep Ipopt's iterates",
          "[riccati][refinement]") {
  // GMRES (the default) and Ipopt's iterative refinement correct the same solves; where the
  // factorization is accurate both reach round-off and the path is Ipopt's. The summary counts
  // GMRES's solves, and an unknown method is refused.
  const std::string method = GENERATE(std::string("gmres"), std::string("richardson"));
  INFO("refinement_method: " << method);
  const nlp::OptionMap m{{"refinement_method", method}};
  compare_with_ipopt("benchmarks/problems/cart_pole_n25.yaml", {}, m);
  compare_with_ipopt("benchmarks/problems/hanging_chain_n4.yaml", {}, m);
  compare_with_ipopt("benchmarks/problems/brachistochrone.yaml", {}, m);
  Loaded l = load("benchmarks/problems/cart_pole.yaml");
  riccati::InteriorPoint s({{"print_level", 5L}, {"refinement_method", method}});
  std::string log;
  s.set_log_sink([&](std::string_view text) { log += text; });
  CHECK(s.solve(l.nlp()).stats.status == "Solve_Succeeded");
  CHECK(log.find("Newton systems: ") != std::string::npos);
  CHECK((log.find("Refinement by GMRES: ") != std::string::npos) == (method == "gmres"));
  CHECK_THROWS_AS(s.set_option("refinement_method", std::string("cg")), nlp::OptionError);
}

TEST_CASE("riccati solver: refinement_backward_tol stops GMRES at round-off on Ipopt's path",
          "[riccati][refinement]") {
  // A solve whose componentwise backward error is a few eps is as exact as K s can be
  // evaluated; the residual left is round-off that further GMRES solves only shuffle. Stopping
  // there (the default, 1e-15) keeps Ipopt's path, as not testing it (0) does, and saves
  // solves on the chain.
  CHECK(std::get<double>(riccati::InteriorPoint().options().at("refinement_backward_tol")) ==
        1e-15);
  const nlp::OptionMap off{{"refinement_backward_tol", 0.0}};
  compare_with_ipopt("benchmarks/problems/cart_pole_n25.yaml", {}, off);
  compare_with_ipopt("benchmarks/problems/hanging_chain_n4.yaml", {}, off);
  const nlp::OptionMap bt{{"refinement_backward_tol", 1e-15}};
  auto gmres_solves = [](const nlp::OptionMap& extra) {
    Loaded l = load("benchmarks/problems/hanging_chain_n4.yaml");
    nlp::OptionMap o = extra;
    o["print_level"] = 5L;
    riccati::InteriorPoint s(o);
    std::string log;
    s.set_log_sink([&](std::string_view text) { log += text; });
    REQUIRE(s.solve(l.nlp()).stats.status == "Solve_Succeeded");
    const std::string key = "Refinement by GMRES: ";
    const auto at = log.find(key);
    REQUIRE(at != std::string::npos);
    return std::stol(log.substr(at + key.size()));
  };
  const long plain = gmres_solves({{"refinement_backward_tol", 0.0}});
  const long stopped = gmres_solves(bt);
  INFO("GMRES solves: " << plain << " without the backward test, " << stopped << " with it");
  CHECK(stopped < plain);
  riccati::InteriorPoint s;
  CHECK_THROWS_AS(s.set_option("refinement_backward_tol", -1.0), nlp::OptionError);
  CHECK_THROWS_AS(s.set_option("refinement_backward_tol", 2.0), nlp::OptionError);
}

TEST_CASE("riccati solver: equality rows as an augmented penalty take Ipopt's iterates",
          "[riccati][augmented]") {
  // equality_rows: augmented condenses the stage rows with the weight 1/delta and iterates their
  // multipliers (conjugate gradients on the method of multipliers) to the exact Newton step;
  // auto does so only after a hard solve left a residual above 1e-8.
  const std::string mode = GENERATE(std::string("augmented"), std::string("auto"));
  INFO("equality_rows: " << mode);
  const nlp::OptionMap aug{{"equality_rows", mode}};
  compare_with_ipopt("benchmarks/problems/cart_pole_n25.yaml", {}, aug);
  compare_with_ipopt("benchmarks/problems/van_der_pol.yaml", {}, aug);
  compare_with_ipopt("benchmarks/problems/brachistochrone.yaml", {}, aug);
  compare_with_ipopt("benchmarks/problems/hanging_chain_n4.yaml", {}, aug);
}

TEST_CASE("riccati solver: the climb's first Newton system solved as Ipopt's",
          "[riccati][augmented][rappelling]") {
  // The climb's first Newton system has rows whose control parts are small against their state
  // parts: the recursion's rank decisions push them back, so the factorization is that of a
  // nearby matrix. Unrefined its first iterate is 4.5e-3 from Ipopt's; refined (either method,
  // 5e-12 measured) the hard rows' first iterate is Ipopt's to round-off. The
  // augmented rows need no rank decision and come within 2e-3 (their rounding at a step of
  // 4.65e-2; measured 5e-4).
  auto first_iterate = [](nlp::Solver& s) {
    Loaded l = load("examples/rappelling/climb_improved.yaml");
    return s.solve(l.nlp()).solution.x;
  };
  const nlp::OptionMap one{{"max_iter", 1L}, {"print_level", 0L}};
  ipopt::IpoptSolver ipopt(one);
  const std::vector<double> xi = first_iterate(ipopt);
  auto distance = [&](const std::string& key, const nlp::OptionValue& value) {
    nlp::OptionMap o = one;
    o[key] = value;
    riccati::InteriorPoint s(o);
    return max_diff(first_iterate(s), xi);
  };
  const double d_gmres = distance("refinement_method", std::string("gmres"));
  const double d_richardson = distance("refinement_method", std::string("richardson"));
  const double d_aug = distance("equality_rows", std::string("augmented"));
  const double d_raw = distance("max_refinement_steps", 0L);
  INFO("first iterate's distance to Ipopt's: gmres " << d_gmres << ", richardson " << d_richardson
                                                     << ", augmented " << d_aug << ", unrefined "
                                                     << d_raw);
  CHECK(d_gmres <= 1e-9);
  CHECK(d_richardson <= 1e-9);
  CHECK(d_aug <= 2e-3);
  CHECK(d_raw >= 1e-3);  // the refinement is what makes the difference
}

TEST_CASE("riccati solver: a tolerance it cannot reach ends at an acceptable point, as Ipopt's",
          "[riccati][acceptable]") {
  // At tol 1e-15 the chain's last steps are round-off and the line search fails. Ipopt does not
  // start a restoration phase at an acceptable point, nor at an almost feasible one; neither does
  // this solver (without those rules it spent its 500 iterations in restoration and left the
  // optimum: 5.756765 against 5.755881).
  Loaded l = load("benchmarks/problems/hanging_chain_n4.yaml");
  const nlp::OptionMap o{{"tol", 1e-15}, {"max_iter", 500L}, {"print_level", 0L}};
  const auto [ip, rc] = solve_both(l.nlp(), o);
  INFO("ipopt: " << ip.stats.status << " " << ip.stats.iterations
                 << " it; riccati: " << rc.stats.status << " " << rc.stats.iterations << " it");
  REQUIRE(ip.stats.status == "Solved_To_Acceptable_Level");
  CHECK(rc.stats.status == "Solved_To_Acceptable_Level");
  CHECK(rc.stats.acceptable);
  CHECK(rc.stats.iterations <= 1.2 * ip.stats.iterations);
  CHECK(std::abs(rc.stats.objective - ip.stats.objective) <= 1e-8 * ip.stats.objective);
}

TEST_CASE("riccati solver: the dense KKT solver takes the same iterates", "[riccati][dense]") {
  Loaded l = load("benchmarks/problems/cart_pole_n25.yaml");
  const nlp::Result a = solve_riccati(l.nlp());
  const nlp::Result b = solve_riccati(l.nlp(), {{"kkt_solver", std::string("dense")}});
  CHECK(a.stats.status == "Solve_Succeeded");
  CHECK(b.stats.iterations == a.stats.iterations);
  CHECK(std::abs(a.stats.objective - b.stats.objective) <= 1e-10 * std::abs(a.stats.objective));
  CHECK(max_diff(a.solution.x, b.solution.x) <= 1e-8);
}

TEST_CASE("riccati solver: warm start and iteration callback", "[riccati][warm]") {
  Loaded l = load("benchmarks/problems/cart_pole_n25.yaml");
  const nlp::Result cold = solve_riccati(l.nlp());
  REQUIRE(cold.stats.success);
  riccati::InteriorPoint s({{"print_level", 0L},
                            {"warm_start_init_point", std::string("yes")},
                            {"mu_init", 1e-8},
                            {"warm_start_bound_push", 1e-9},
                            {"warm_start_mult_bound_push", 1e-9}});
  const nlp::Result warm = s.solve(l.nlp(), &cold.solution);
  CHECK(warm.stats.success);
  CHECK(warm.stats.iterations < cold.stats.iterations / 2 + 1);
  CHECK(std::abs(warm.stats.objective - cold.stats.objective) <=
        1e-7 * std::abs(cold.stats.objective));
  int calls = 0;
  riccati::InteriorPoint stop({{"print_level", 0L}});
  const nlp::Result r = stop.solve(l.nlp(), nullptr, [&](int it, double, double, double) {
    ++calls;
    return it < 3;
  });
  CHECK(r.stats.status == "User_Requested_Stop");
  CHECK(calls == 4);
  CHECK(r.solution.x.size() == static_cast<std::size_t>(l.nlp().n_var()));
}

TEST_CASE("riccati solver: a restoration phase at the start, dynamics relaxed or kept",
          "[riccati][resto]") {
  // start_with_resto makes the first iteration a feasibility restoration phase; from there the
  // method must still reach Ipopt's optimum, whether the phase relaxes the dynamics rows (Ipopt's
  // restoration problem: the relaxed shape, extra controls per dynamics row) or keeps them exact.
  for (const std::string file :
       {"benchmarks/problems/brachistochrone.yaml", "benchmarks/problems/cart_pole_n25.yaml"}) {
    Loaded l = load(file);
    const nlp::Result ip = solve_ipopt(l.nlp());
    REQUIRE(ip.stats.success);
    for (const std::string relax : {"yes", "no"}) {
      INFO(file << ", resto_relax_dynamics " << relax);
      std::string log;
      riccati::InteriorPoint s({{"tol", 1e-8},
                                {"print_level", 5L},
                                {"start_with_resto", std::string("yes")},
                                {"resto_relax_dynamics", relax}});
      s.set_log_sink([&](std::string_view t) { log += t; });
      const nlp::Result r = s.solve(l.nlp());
      INFO(log);
      CHECK(r.stats.status == "Solve_Succeeded");
      CHECK(std::abs(r.stats.objective - ip.stats.objective) <=
            1e-6 * std::max(1.0, std::abs(ip.stats.objective)));
      CHECK(r.stats.constraint_violation <= 1e-8);
      CHECK(log.find("   0r ") != std::string::npos);  // the phase ran (its log lines)
    }
  }
}

TEST_CASE("riccati solver: the restoration phase takes Ipopt's steps", "[riccati][resto]") {
  // B1 started in restoration: the phase's iterates are Ipopt 3.11's, to 2e-10 after ten
  // iterations (Ipopt numbers the phase's start as an iteration of its own, hence its 11). What
  // that took: the proximity term's weight sqrt(mu) at the phase's current mu, its derivatives
  // weighted by D_R as Ipopt 3.11 does (resto_proximity_form), the phase's barrier test on the
  // scaled error, and its end on the max-norm infeasibility. Before, the first step was 5 % off.
  Loaded l = load("benchmarks/problems/cart_pole.yaml");
  ipopt::IpoptSolver ipopt(
      {{"start_with_resto", std::string("yes")}, {"max_iter", 11L}, {"print_level", 0L}});
  const nlp::Result ip = ipopt.solve(l.nlp());
  auto riccati_x = [&](const std::string& form) {
    riccati::InteriorPoint ric({{"start_with_resto", std::string("yes")},
                                {"max_iter", 10L},
                                {"print_level", 0L},
                                {"resto_proximity_form", form}});
    return ric.solve(l.nlp()).solution.x;
  };
  const double d311 = rel_diff(riccati_x("ipopt-3.11"), ip.solution.x),
               exact = rel_diff(riccati_x("exact"), ip.solution.x);
  INFO("after ten iterations: ipopt-3.11 form " << d311 << ", exact form " << exact);
  CHECK(d311 <= 1e-8);
  CHECK(exact > 1e-4);  // the other form is another phase (and so a test of the option)
}

TEST_CASE("riccati solver: a failing restoration line search resets p and n (second level)",
          "[riccati][resto]") {
  // Filter margins of 0.9 (Ipopt's 1e-5 and 1e-8) make the phase's line search fail on the
  // chain (n = 4) started in restoration, twice, in both builds measured. Ipopt's answer there
  // (RestoRestorationPhase) is to keep x, s and the multipliers and reset p and n to their
  // closed form at the current residuals; from there the solve reaches Ipopt's optimum. With
  // resto_second_level no, the first such point ends the phase: Restoration_Failed, saying why.
  // (Until the phase's exit test and proximity weight were Ipopt's, the brachistochrone with
  // margins of 0.5 did this; its phase now succeeds there as Ipopt's does.)
  Loaded l = load("benchmarks/problems/hanging_chain_n4.yaml");
  const nlp::Result ip = solve_ipopt(l.nlp());
  REQUIRE(ip.stats.success);
  for (const std::string second : {"yes", "no"}) {
    INFO("resto_second_level " << second);
    std::string log;
    riccati::InteriorPoint s({{"print_level", 5L},
                              {"start_with_resto", std::string("yes")},
                              {"gamma_theta", 0.9},
                              {"gamma_phi", 0.9},
                              {"resto_second_level", second}});
    s.set_log_sink([&](std::string_view t) { log += t; });
    const nlp::Result r = s.solve(l.nlp());
    INFO(log);
    if (second == "yes") {
      CHECK(r.stats.status == "Solve_Succeeded");
      CHECK(std::abs(r.stats.objective - ip.stats.objective) <=
            1e-6 * std::abs(ip.stats.objective));
      CHECK(log.find("Restoration line searches that failed and reset p and n") !=
            std::string::npos);
    } else {
      CHECK(r.stats.status == "Restoration_Failed");
      CHECK(log.find("its line search found no acceptable step above alpha_min") !=
            std::string::npos);
      CHECK(log.find("reset p and n") == std::string::npos);
    }
  }
}

TEST_CASE("riccati solver: pivot_tol reaches the recursion's inertia test", "[riccati]") {
  // The chain's stages have three controls; a pivot after elimination is below its diagonal
  // entry, so at pivot_tol 0.999 no Newton system has the right inertia for any delta_w.
  Loaded l = load("benchmarks/problems/hanging_chain_n4.yaml");
  riccati::InteriorPoint plain({{"print_level", 0L}});
  CHECK(plain.solve(l.nlp()).stats.status == "Solve_Succeeded");
  riccati::InteriorPoint strict({{"print_level", 0L}, {"pivot_tol", 0.999}});
  const nlp::Result r = strict.solve(l.nlp());
  CHECK_FALSE(r.stats.success);
}

TEST_CASE("riccati solver: lu_pivot_threshold reaches the recursion's row elimination",
          "[riccati][rappelling]") {
  // The short jump's stage rows have several controls each, so which one a row fixes depends on
  // the threshold: 1 (by magnitude) and the default (by curvature) give other rounding and, after
  // 30 iterations, other iterates; the same threshold twice gives the same bits.
  Loaded l = load("tests/cli/data/mini_jump_improved.yaml");
  auto run = [&](double threshold) {
    riccati::InteriorPoint s(
        {{"tol", 1e-6}, {"max_iter", 30L}, {"print_level", 0L}, {"lu_pivot_threshold", threshold}});
    return s.solve(l.nlp()).solution.x;
  };
  const std::vector<double> weighted = run(0.1), again = run(0.1), magnitude = run(1.0);
  CHECK(max_diff(weighted, again) == 0.0);
  CHECK(max_diff(weighted, magnitude) > 1e-9);
  riccati::InteriorPoint bad;
  CHECK_THROWS_AS(bad.set_option("lu_pivot_threshold", 0.0), nlp::OptionError);
}

TEST_CASE("riccati solver: a failed restoration phase says why", "[riccati][resto]") {
  // max_resto_iter 0: started in the phase, on the cart-pole's infeasible guess, it fails after
  // its first step, before it could see that step restore feasibility, and there is no
  // acceptable point to go back to. The status is Ipopt's; the summary names the reason and the
  // iteration, and the last iterate is still returned.
  Loaded l = load("benchmarks/problems/cart_pole_n25.yaml");
  std::string log;
  riccati::InteriorPoint s(
      {{"print_level", 5L}, {"start_with_resto", std::string("yes")}, {"max_resto_iter", 0L}});
  s.set_log_sink([&](std::string_view t) { log += t; });
  const nlp::Result r = s.solve(l.nlp());
  INFO(log);
  CHECK(r.stats.status == "Restoration_Failed");
  CHECK_FALSE(r.stats.success);
  CHECK(log.find("The restoration phase failed at iteration ") != std::string::npos);
  CHECK(log.find("max_resto_iter reached") != std::string::npos);
  CHECK(r.solution.x.size() == static_cast<std::size_t>(l.nlp().n_var()));
}

TEST_CASE("riccati solver: Ipopt's filter reset in the same iteration as Ipopt's",
          "[riccati][rappelling]") {
  // Ipopt empties its filter when in filter_reset_trigger (5) successive iterations the trial
  // rejected last was rejected by the filter (FilterLSAcceptor's heuristic). On the short jump
  // the two solvers' iterates agree to 4-5 digits for about 35 iterations, and both reset the
  // filter at the same iteration (the 10th). Both logs say where; 12 iterations suffice.
  Loaded l = load("tests/cli/data/mini_jump_improved.yaml");
  auto reset_at = [](const std::string& log, const std::string& mark, const std::string& iter_key) {
    const auto at = log.find(mark);
    if (at == std::string::npos) return -1;
    const auto k = log.rfind(iter_key, at);
    if (k == std::string::npos) return -2;
    return std::atoi(log.c_str() + k + iter_key.size());
  };
  std::string ilog, rlog;
  ipopt::IpoptSolver ipopt({{"tol", 1e-6}, {"max_iter", 12L}, {"print_level", 7L}});
  ipopt.set_log_sink([&](std::string_view t) { ilog += t; });
  ipopt.solve(l.nlp());
  riccati::InteriorPoint ric({{"tol", 1e-6}, {"max_iter", 12L}, {"print_level", 6L}});
  ric.set_log_sink([&](std::string_view t) { rlog += t; });
  ric.solve(l.nlp());
  const int ipopt_at =
      reset_at(ilog, "Resetting filter", "Finding Acceptable Trial Point for Iteration ");
  const int riccati_at = reset_at(rlog, "filter reset in iteration ", "filter reset in iteration ");
  INFO("Ipopt resets in iteration " << ipopt_at << ", riccati in " << riccati_at);
  REQUIRE(ipopt_at >= 0);
  CHECK(riccati_at == ipopt_at);
  // max_filter_resets 0 turns the heuristic off.
  std::string off;
  riccati::InteriorPoint none(
      {{"tol", 1e-6}, {"max_iter", 12L}, {"print_level", 6L}, {"max_filter_resets", 0L}});
  none.set_log_sink([&](std::string_view t) { off += t; });
  none.solve(l.nlp());
  CHECK(off.find("filter reset") == std::string::npos);
}

TEST_CASE("riccati solver: the short jump's first step is Ipopt's", "[riccati][rappelling]") {
  // Ipopt computes its gradient-based scaling at the starting point as given, before pushing it
  // into the bounds; at the pushed point the factors differ and so does every step. On the short
  // jump the first step then differed from Ipopt's by 1.5e-6 relative (in x after one iteration);
  // with the scaling at the same point what is left, 1e-7, is the recursion's rounding on this
  // ill-conditioned system (the first KKT matrix's condition number is about 1e14).
  Loaded l = load("tests/cli/data/mini_jump_improved.yaml");
  const nlp::OptionMap o{{"tol", 1e-6}, {"max_iter", 1L}, {"print_level", 0L}};
  const auto [ip, rc] = solve_both(l.nlp(), o);
  REQUIRE(ip.stats.iterations == 1);
  REQUIRE(rc.stats.iterations == 1);
  const double d = rel_diff(rc.solution.x, ip.solution.x);
  INFO("relative difference after one iteration: " << d);
  CHECK(d <= 5e-7);
}

TEST_CASE("riccati solver: the short rappelling jump as Ipopt solves it", "[riccati][rappelling]") {
  // The rope-biped's short jump (11 intervals, free dt, contacts, friction cones): degenerate
  // enough that the two solvers' iterates part after a few dozen iterations (flat directions of
  // the forces), but both must converge to the same optimum: the objective to 1e-6 relative
  // and the motion's horizon to 1e-5 s.
  Loaded l = load("tests/cli/data/mini_jump_improved.yaml");
  const nlp::OptionMap o{
      {"tol", 1e-6}, {"constr_viol_tol", 1e-6}, {"max_iter", 3000L}, {"print_level", 0L}};
  const auto [ip, rc] = solve_both(l.nlp(), o);
  INFO("ipopt: " << ip.stats.status << " " << ip.stats.iterations
                 << " it, f = " << ip.stats.objective << "; riccati: " << rc.stats.status << " "
                 << rc.stats.iterations << " it, f = " << rc.stats.objective);
  REQUIRE(ip.stats.status == "Solve_Succeeded");
  CHECK(rc.stats.status == ip.stats.status);
  CHECK(std::abs(rc.stats.objective - ip.stats.objective) <= 1e-6 * std::abs(ip.stats.objective));
  CHECK(rc.stats.constraint_violation <= 1e-6);
  auto horizon = [&](const nlp::Result& r) {
    const std::vector<double> t = l.disc->trajectories(r.solution.x).time;
    return t.back() - t.front();
  };
  CHECK(std::abs(horizon(rc) - horizon(ip)) <= 1e-5);
  // With the weak state rows as a border (weak_row_tol): the same optimum, and the summary says
  // how many rows it bordered: at least the plane and wall-normal velocity rows of both feet at
  // the touch-down (4), at most max_weak_rows (32). (It finds 6.)
  nlp::OptionMap ow = o;
  ow["weak_row_tol"] = 0.05;
  ow["print_level"] = 5L;
  riccati::InteriorPoint weak(ow);
  std::string log;
  weak.set_log_sink([&](std::string_view t) { log += t; });
  const nlp::Result rw = weak.solve(l.nlp());
  INFO("weak_row_tol 0.05: " << rw.stats.status << " " << rw.stats.iterations
                             << " it, f = " << rw.stats.objective);
  CHECK(rw.stats.status == ip.stats.status);
  CHECK(std::abs(rw.stats.objective - ip.stats.objective) <= 1e-6 * std::abs(ip.stats.objective));
  CHECK(std::abs(horizon(rw) - horizon(ip)) <= 1e-5);
  const std::string key = "Weak state rows kept as a border (weak_row_tol): up to ";
  const auto at = log.find(key);
  REQUIRE(at != std::string::npos);
  const int bordered = std::stoi(log.substr(at + key.size()));
  CHECK(bordered >= 4);
  CHECK(bordered <= 32);
}

TEST_CASE("riccati solver: print_step_limit names the bounds that cut each step",
          "[riccati][log]") {
  // The cart-pole (B1: a force box, a track box on x), the brachistochrone (B3: a bounded free
  // T) and the short rappelling jump (inequality rows): one "step limit" line per line search
  // (each iteration outside a restoration phase) before its log line, whose first bound's fraction
  // is alpha_max, named by variable and stage, as a parameter, or by row, family and stage. The
  // option only prints: the iterates are those without it, bit for bit.
  std::string all;
  for (const char* file :
       {"benchmarks/problems/cart_pole_n25.yaml", "benchmarks/problems/brachistochrone.yaml",
        "tests/cli/data/mini_jump_improved.yaml"}) {
    INFO(file);
    Loaded l = load(file);
    const nlp::Result plain = solve_riccati(l.nlp(), {{"print_level", 0L}});
    riccati::InteriorPoint s({{"tol", 1e-8}, {"print_level", 5L}, {"print_step_limit", "yes"}});
    std::string log;
    s.set_log_sink([&](std::string_view text) { log += text; });
    const nlp::Result r = s.solve(l.nlp());
    CHECK(r.stats.iterations == plain.stats.iterations);
    CHECK(r.solution.x == plain.solution.x);
    int lines = 0, named = 0, iterations = 0;
    std::istringstream is(log);
    const std::string prefix = "step limit: alpha_max ";
    for (std::string text; std::getline(is, text);) {
      // An iteration's line (a restoration phase's carry a letter after the number).
      const std::size_t digits = text.find_first_not_of(' ');
      const std::size_t after = text.find_first_not_of("0123456789", digits);
      if (digits != std::string::npos && after != digits && after != std::string::npos &&
          text.compare(after, 2, "  ") == 0 && std::stoi(text.substr(digits)) > 0)
        ++iterations;
      if (text.rfind(prefix, 0) != 0) continue;
      ++lines;
      std::size_t used = 0;
      const double alpha_max = std::stod(text.substr(prefix.size()), &used);
      std::string rest = text.substr(prefix.size() + used);
      if (rest.rfind(": ", 0) != 0) continue;
      ++named;
      const double first = std::stod(rest.substr(2), &used);
      // The nearest bound's fraction is alpha_max unless it is beyond a full step.
      CHECK(std::min(1.0, first) == Approx(alpha_max).epsilon(1e-2));
      rest = rest.substr(2 + used + 1);
      INFO(rest);
      const bool variable = rest.rfind("x[", 0) == 0 || rest.rfind("u[", 0) == 0;
      const bool parameter = rest.rfind("p[", 0) == 0;
      const bool row = rest.rfind("row ", 0) == 0;
      CHECK((variable || parameter || row));
      if (variable) CHECK(rest.find("] of stage ") != std::string::npos);
      if (row) CHECK(rest.find(", stage ") != std::string::npos);
      CHECK(rest.find(" at ") != std::string::npos);
    }
    CHECK(lines == iterations);
    CHECK(iterations >= r.stats.iterations - 5);  // a restoration phase's own are not counted
    CHECK(named > 0);
    all += log;
  }
  CHECK(all.find(" of stage ") != std::string::npos);
  CHECK(all.find(" p[0] at ") != std::string::npos);
  CHECK(all.find(" (rope_pull_only, stage ") != std::string::npos);
}

TEST_CASE("riccati solver: threads give the one-thread iterates bit for bit",
          "[riccati][threads]") {
  // The KKT solve's stage loops (products with K, residuals, the QP's assembly, J dx) on two
  // threads: every stage's arithmetic is the serial one's, so the whole solve is the same to the
  // last bit: B1 (a border), B3 (a free T), the short jump (inequality rows, delta_c), and B1
  // started in restoration (the relaxed shape). The option's range is checked.
  struct Case {
    const char* file;
    nlp::OptionMap extra;
  };
  const std::vector<Case> cases = {
      {"benchmarks/problems/cart_pole_n25.yaml", {}},
      {"benchmarks/problems/brachistochrone.yaml", {}},
      {"tests/cli/data/mini_jump_improved.yaml", {}},
      {"benchmarks/problems/cart_pole_n25.yaml", {{"start_with_resto", std::string("yes")}}},
  };
  for (const Case& c : cases) {
    INFO(c.file << (c.extra.empty() ? "" : ", start_with_resto"));
    Loaded l = load(c.file);
    const nlp::Result one = solve_riccati(l.nlp(), c.extra);
    nlp::OptionMap two = c.extra;
    two["threads"] = 2L;
    const nlp::Result r = solve_riccati(l.nlp(), two);
    CHECK(r.stats.status == one.stats.status);
    CHECK(r.stats.iterations == one.stats.iterations);
    CHECK(r.solution.x == one.solution.x);
    CHECK(r.solution.lam_g == one.solution.lam_g);
    CHECK(r.solution.lam_x == one.solution.lam_x);
    CHECK(one.stats.success);
  }
  riccati::InteriorPoint s;
  CHECK_THROWS_AS(s.set_option("threads", 0L), nlp::OptionError);
  CHECK_THROWS_AS(s.set_option("threads", 65L), nlp::OptionError);
}
