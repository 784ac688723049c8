#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include "belay/ipopt/solver.hpp"
#include "belay/nlp/violation.hpp"
#include "test_problems.hpp"

using namespace belay;
using belay::ipopt::IpoptSolver;
namespace t = belay::nlp::test;

namespace {

IpoptSolver quiet(nlp::OptionMap extra = {}) {
  extra.emplace("print_level", 0L);
  extra.emplace("sb", "yes");
  return IpoptSolver(extra);
}

}  // namespace

TEST_CASE("HS071 reaches the known optimum", "[ipopt]") {
  t::Hs071 p;
  auto solver = quiet();
  CHECK(solver.name() == "ipopt");
  const auto r = solver.solve(p);
  const auto& s = r.stats;
  CHECK(s.status == "Solve_Succeeded");
  CHECK(s.success);
  CHECK_FALSE(s.acceptable);
  CHECK(s.objective == Approx(t::Hs071::f_star).epsilon(1e-7));
  REQUIRE(r.solution.x.size() == 4);
  CHECK(r.solution.x[0] == Approx(1.0).margin(1e-6));
  CHECK(r.solution.x[1] == Approx(4.7429994).epsilon(1e-6));
  CHECK(r.solution.x[2] == Approx(3.8211503).epsilon(1e-6));
  CHECK(r.solution.x[3] == Approx(1.3794082).epsilon(1e-6));
  CHECK(s.iterations > 3);
  CHECK(s.iterations < 30);
  CHECK(s.constraint_violation < 1e-7);
  CHECK(s.constraint_violation == Approx(nlp::max_violation(p, r.solution.x)).margin(1e-12));
  CHECK(s.dual_infeasibility < 1e-7);
  // Multipliers (Ipopt's tutorial values, in belay's convention): the product is at its lower
  // bound (lam <= 0), x1 at its lower bound (lam_x <= 0).
  REQUIRE(r.solution.lam_g.size() == 2);
  CHECK(r.solution.lam_g[0] == Approx(-0.55229366).epsilon(1e-5));
  CHECK(r.solution.lam_g[1] == Approx(0.16146856).epsilon(1e-5));
  REQUIRE(r.solution.lam_x.size() == 4);
  CHECK(r.solution.lam_x[0] == Approx(-1.08787121).epsilon(1e-5));
  CHECK(std::abs(r.solution.lam_x[1]) < 1e-6);
}

TEST_CASE("Statistics count and time the problem's evaluations", "[ipopt]") {
  t::Hs071 p;
  const auto s = quiet().solve(p).stats;
  CHECK(s.eval_time > 0);
  CHECK(s.wall_time > s.eval_time);
  CHECK(s.n_eval_f >= s.iterations);
  CHECK(s.n_eval_grad_f >= s.iterations);
  CHECK(s.n_eval_g >= s.iterations);
  CHECK(s.n_eval_jac_g >= s.iterations);
  CHECK(s.n_eval_hessian == s.iterations);  // one per iteration, none at the final point
  CHECK(s.n_eval_f > 0);
}

TEST_CASE("Bounded Rosenbrock stops on the bound with its multiplier", "[ipopt]") {
  t::BoundedRosenbrock p;
  const auto r = quiet().solve(p);
  CHECK(r.stats.success);
  CHECK(r.stats.objective == Approx(0.25).epsilon(1e-7));
  CHECK(r.solution.x[0] == Approx(0.5).epsilon(1e-7));
  CHECK(r.solution.x[1] == Approx(0.25).epsilon(1e-7));
  CHECK(r.solution.lam_g.empty());
  CHECK(r.solution.lam_x[0] == Approx(1.0).epsilon(1e-6));  // upper bound active: positive
  CHECK(std::abs(r.solution.lam_x[1]) < 1e-8);
}

TEST_CASE("Equality-constrained QP: multipliers follow belay's sign convention", "[ipopt]") {
  t::EqualityQp p;
  const auto r = quiet({{"tol", 1e-10}}).solve(p);
  REQUIRE(r.stats.success);
  const auto& x = r.solution.x;
  CHECK(r.stats.objective == Approx(t::EqualityQp::f_star).epsilon(1e-7));
  CHECK(x[0] == Approx(0.4).epsilon(1e-7));
  CHECK(x[1] == Approx(0.6).epsilon(1e-7));
  CHECK(x[2] == Approx(1.0).epsilon(1e-7));
  CHECK(x[3] == Approx(1.0).epsilon(1e-7));
  const auto& lg = r.solution.lam_g;
  const auto& lx = r.solution.lam_x;
  CHECK(lg[0] == Approx(-0.5).epsilon(1e-6));
  CHECK(lg[1] == Approx(0.1).epsilon(1e-6));
  CHECK(lx[2] == Approx(1.0).epsilon(1e-6));
  CHECK(lx[3] == Approx(-1.0).epsilon(1e-6));
  CHECK(std::abs(lx[0]) < 1e-8);
  // The convention itself: grad f + J^T lam_g + lam_x = 0.
  std::vector<double> grad(4);
  p.eval_grad_f(x, grad);
  CHECK(std::abs(grad[0] + lg[0] + lg[1] + lx[0]) < 1e-7);
  CHECK(std::abs(grad[1] + lg[0] - lg[1] + lx[1]) < 1e-7);
  CHECK(std::abs(grad[2] + lx[2]) < 1e-7);
  CHECK(std::abs(grad[3] + lx[3]) < 1e-7);
}

TEST_CASE("Fixed variables get their multipliers too", "[ipopt]") {
  // Ipopt 3.11 removes fixed variables and reports 0 for their multipliers; belay fills them in.
  t::EqualityQp p;
  p.x_lb[3] = p.x_ub[3] = 1;  // x3 fixed where its lower bound was active: lam_x3 = -1
  p.x_lb[2] = p.x_ub[2] = 0;  // x2 fixed below its optimum 2: grad f = -2, lam_x2 = +2
  const auto r = quiet({{"tol", 1e-10}}).solve(p);
  REQUIRE(r.stats.success);
  CHECK(r.solution.x[2] == 0);
  CHECK(r.solution.x[3] == 1);
  CHECK(r.solution.lam_x[2] == Approx(2.0).epsilon(1e-8));
  CHECK(r.solution.lam_x[3] == Approx(-1.0).epsilon(1e-8));
  CHECK(r.solution.lam_g[0] == Approx(-0.5).epsilon(1e-6));
}

TEST_CASE("An infeasible problem is reported as such, with its last iterate", "[ipopt]") {
  t::Infeasible p;
  const auto r = quiet().solve(p);
  CHECK(r.stats.status == "Infeasible_Problem_Detected");
  CHECK_FALSE(r.stats.success);
  REQUIRE(r.solution.x.size() == 2);
  CHECK(r.solution.lam_g.size() == 2);
  CHECK(r.stats.constraint_violation > 0.1);
  CHECK(r.stats.constraint_violation == Approx(nlp::max_violation(p, r.solution.x)));
  CHECK(r.stats.iterations > 0);
}

TEST_CASE("Maximum_Iterations_Exceeded returns the last iterate", "[ipopt]") {
  t::Hs071 p;
  const auto r = quiet({{"max_iter", 3L}}).solve(p);
  CHECK(r.stats.status == "Maximum_Iterations_Exceeded");
  CHECK_FALSE(r.stats.success);
  CHECK(r.stats.iterations == 3);
  CHECK(r.solution.x.size() == 4);
  CHECK(r.solution.x != std::vector<double>{1, 5, 5, 1});
}

TEST_CASE("Acceptable level", "[ipopt]") {
  // An unreachable tolerance, a loose acceptable one reached at once.
  t::Hs071 p;
  const auto r =
      quiet({{"tol", 1e-30}, {"acceptable_tol", 1e-2}, {"acceptable_iter", 1L}}).solve(p);
  CHECK(r.stats.status == "Solved_To_Acceptable_Level");
  CHECK(r.stats.success);
  CHECK(r.stats.acceptable);
}

TEST_CASE("Without a final point from Ipopt, the starting point is returned", "[ipopt]") {
  // Two equalities on one variable: Ipopt stops before iterating, without finalize_solution.
  struct TooFewDof : t::TestProblem {
    TooFewDof() {
      x_lb = {-t::inf};
      x_ub = {t::inf};
      g_lb = g_ub = {1, 2};
      x0 = {0.5};
      dense_patterns();
    }
    bool eval_f(std::span<const double> x, double& f) override { return f = x[0] * x[0], true; }
    bool eval_grad_f(std::span<const double> x, std::span<double> g) override {
      return g[0] = 2 * x[0], true;
    }
    bool eval_g(std::span<const double> x, std::span<double> g) override {
      g[0] = x[0];
      g[1] = 2 * x[0];
      return true;
    }
    bool eval_jac_g(std::span<const double>, std::span<double> v) override {
      v[0] = 1;
      v[1] = 2;
      return true;
    }
    bool eval_hessian(std::span<const double>, double s, std::span<const double>,
                      std::span<double> v) override {
      return v[0] = 2 * s, true;
    }
  } p;
  const auto r = quiet().solve(p);
  CHECK(r.stats.status == "Not_Enough_Degrees_Of_Freedom");
  CHECK_FALSE(r.stats.success);
  CHECK(r.solution.x == std::vector<double>{0.5});
  CHECK(r.solution.lam_g.empty());
  CHECK(r.stats.objective == 0.25);
  CHECK(r.stats.constraint_violation == Approx(1.0));
}

TEST_CASE("Two solves of the same problem take the same iterations", "[ipopt]") {
  t::Hs071 p;
  auto solver = quiet();
  const auto a = solver.solve(p);
  const auto b = solver.solve(p);
  CHECK(a.stats.iterations == b.stats.iterations);
  CHECK(a.stats.n_eval_f == b.stats.n_eval_f);
  CHECK(a.solution.x == b.solution.x);
  CHECK(a.stats.objective == b.stats.objective);
}

TEST_CASE("A warm start from the solution converges in a few iterations", "[ipopt]") {
  t::Hs071 p;
  auto solver = quiet({{"tol", 1e-9}});
  const auto cold = solver.solve(p);
  REQUIRE(cold.stats.success);
  solver.set_option("warm_start_bound_push", 1e-9);
  solver.set_option("warm_start_mult_bound_push", 1e-9);
  solver.set_option("mu_init", 1e-9);
  const auto warm = solver.solve(p, &cold.solution);
  CHECK(warm.stats.success);
  CHECK(warm.stats.iterations <= 3);
  CHECK(warm.stats.iterations < cold.stats.iterations);
  CHECK(warm.stats.objective == Approx(t::Hs071::f_star).epsilon(1e-7));

  SECTION("a primal-only warm start is accepted") {
    nlp::Point primal{cold.solution.x, {}, {}};
    const auto r = quiet().solve(p, &primal);
    CHECK(r.stats.success);
  }
  SECTION("a warm start of the wrong size is refused") {
    nlp::Point bad{{1, 2}, {}, {}};
    CHECK_THROWS_WITH(solver.solve(p, &bad), Catch::Contains("warm start x has 2 entries"));
  }
}

TEST_CASE("The iteration callback sees every iteration and can stop", "[ipopt]") {
  t::Hs071 p;
  auto solver = quiet();
  std::vector<int> iters;
  double last_inf_pr = -1;
  const auto r = solver.solve(p, nullptr, [&](int it, double, double inf_pr, double) {
    iters.push_back(it);
    last_inf_pr = inf_pr;
    return true;
  });
  REQUIRE_FALSE(iters.empty());
  CHECK(iters.front() == 0);
  CHECK(iters.back() == r.stats.iterations);
  CHECK(last_inf_pr < 1e-7);

  const auto stopped =
      solver.solve(p, nullptr, [](int it, double, double, double) { return it < 2; });
  CHECK(stopped.stats.status == "User_Requested_Stop");
  CHECK_FALSE(stopped.stats.success);
  CHECK(stopped.stats.iterations == 2);

  CHECK_THROWS_WITH(solver.solve(p, nullptr,
                                 [](int it, double, double, double) -> bool {
                                   if (it == 1) throw std::runtime_error("stop here");
                                   return true;
                                 }),
                    "stop here");
}

TEST_CASE("Failed evaluations reach Ipopt, which shortens its step", "[ipopt]") {
  t::LogBarrier p;
  const auto r = quiet().solve(p);
  CHECK(r.stats.success);
  CHECK(r.solution.x[0] == Approx(1.0).epsilon(1e-6));
  CHECK(p.failures > 0);
}

TEST_CASE("An exception in an evaluation is rethrown from solve", "[ipopt]") {
  struct Throws : t::Hs071 {
    int calls = 0;
    bool eval_hessian(std::span<const double> x, double s, std::span<const double> l,
                      std::span<double> v) override {
      if (++calls == 3) throw std::runtime_error("model blew up");
      return Hs071::eval_hessian(x, s, l, v);
    }
  } p;
  CHECK_THROWS_WITH(quiet().solve(p), "model blew up");
}

TEST_CASE("A malformed problem is refused before Ipopt runs", "[ipopt]") {
  t::Hs071 p;
  p.hess.row[1] = 0;  // (0, 1): upper triangle
  p.hess.col[1] = 1;
  CHECK_THROWS_WITH(quiet().solve(p), Catch::Contains("above the diagonal"));
}

TEST_CASE("The log goes to the sink, at Ipopt's print_level", "[ipopt]") {
  t::Hs071 p;
  IpoptSolver solver({{"print_level", 5L}, {"sb", "yes"}});
  std::string log;
  solver.set_log_sink([&](std::string_view s) { log.append(s); });
  const auto r = solver.solve(p);
  CHECK(r.stats.success);
  CHECK_THAT(log, Catch::Contains("iter    objective    inf_pr"));
  CHECK_THAT(log, Catch::Contains("EXIT: Optimal Solution Found."));

  log.clear();
  solver.set_option("print_level", 0L);
  solver.solve(p);
  CHECK(log.empty());
}
