// The NLopt backend on small analytic NLPs: each algorithm, the conversion of the rows, the size
// refusal, failures that keep their point, the iteration callback and the options.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

#include "belay/nlopt/solver.hpp"
#include "belay/nlp/violation.hpp"
#include "test_problems.hpp"

using namespace belay;
using belay::nlopt::NloptSolver;
namespace t = belay::nlp::test;

namespace {

struct Algorithm {
  const char* label;
  nlp::OptionMap options;
  double rel;  // how close to f* it gets with the default tolerances
};

std::vector<Algorithm> algorithms() {
  return {{"slsqp", {{"algorithm", std::string("slsqp")}}, 1e-8},
          {"auglag + lbfgs",
           {{"algorithm", std::string("auglag")}, {"local", std::string("lbfgs")}},
           1e-5},
          {"auglag + slsqp",
           {{"algorithm", std::string("auglag")}, {"local", std::string("slsqp")}},
           1e-5}};
}

// min (x0 - 3)^2 + (x1 - 3)^2 s.t. 1 <= x0 + x1 <= 2 (two-sided), a row with no bounds at all,
// and bounds written as +-1e20 (infinite): x* = (1, 1), f* = 8.
class TwoSided : public t::TestProblem {
 public:
  TwoSided() {
    x_lb = {-1e20, -t::inf};
    x_ub = {1e20, 5};
    g_lb = {1, -t::inf};
    g_ub = {2, 1e19};
    x0 = {0, 0};
    dense_patterns();
  }
  bool eval_f(std::span<const double> x, double& f) override {
    f = (x[0] - 3) * (x[0] - 3) + (x[1] - 3) * (x[1] - 3);
    return true;
  }
  bool eval_grad_f(std::span<const double> x, std::span<double> g) override {
    g[0] = 2 * (x[0] - 3);
    g[1] = 2 * (x[1] - 3);
    return true;
  }
  bool eval_g(std::span<const double> x, std::span<double> g) override {
    g[0] = x[0] + x[1];
    g[1] = x[0] * x[1];
    return true;
  }
  bool eval_jac_g(std::span<const double> x, std::span<double> v) override {
    v[0] = 1;
    v[1] = 1;
    v[2] = x[1];
    v[3] = x[0];
    return true;
  }
  bool eval_hessian(std::span<const double>, double, std::span<const double>,
                    std::span<double>) override {
    return true;
  }
};

// n separable variables, one equality sum x = 1 (for the size limits).
class Wide : public t::TestProblem {
 public:
  explicit Wide(int n) {
    x_lb.assign(static_cast<std::size_t>(n), -1);
    x_ub.assign(static_cast<std::size_t>(n), 1);
    x0.assign(static_cast<std::size_t>(n), 0);
    g_lb = {1};
    g_ub = {1};
    jac = {1, n, std::vector<int>(static_cast<std::size_t>(n), 0), {}};
    for (int j = 0; j < n; ++j) jac.col.push_back(j);
    hess = {n, n, {}, {}};
  }
  bool eval_f(std::span<const double> x, double& f) override {
    f = 0;
    for (double v : x) f += v * v;
    return true;
  }
  bool eval_grad_f(std::span<const double> x, std::span<double> g) override {
    for (std::size_t j = 0; j < x.size(); ++j) g[j] = 2 * x[j];
    return true;
  }
  bool eval_g(std::span<const double> x, std::span<double> g) override {
    g[0] = 0;
    for (double v : x) g[0] += v;
    return true;
  }
  bool eval_jac_g(std::span<const double>, std::span<double> v) override {
    for (auto& e : v) e = 1;
    return true;
  }
  bool eval_hessian(std::span<const double>, double, std::span<const double>,
                    std::span<double>) override {
    return true;
  }
};

}  // namespace

TEST_CASE("HS071 reaches the known optimum with every algorithm", "[nlopt]") {
  for (const auto& a : algorithms()) {
    INFO(a.label);
    t::Hs071 p;
    NloptSolver solver(a.options);
    CHECK(solver.name() == "nlopt");
    const auto r = solver.solve(p);
    const auto& s = r.stats;
    INFO(s.status << ", " << s.iterations << " iterations, f = " << s.objective);
    CHECK(s.success);
    CHECK((s.status == "FTOL_REACHED" || s.status == "XTOL_REACHED" || s.status == "SUCCESS"));
    CHECK(s.objective == Approx(t::Hs071::f_star).epsilon(a.rel));
    REQUIRE(r.solution.x.size() == 4);
    CHECK(r.solution.x[1] == Approx(4.7429994).epsilon(1e-3));
    CHECK(s.constraint_violation <= 1e-8);
    CHECK(s.constraint_violation == Approx(nlp::max_violation(p, r.solution.x)).margin(1e-14));
    // NLopt computes no multipliers.
    CHECK(r.solution.lam_g.empty());
    CHECK(r.solution.lam_x.empty());
    CHECK(std::isnan(s.dual_infeasibility));
    CHECK(s.iterations > 3);
    CHECK(s.n_eval_f >= s.iterations);
    CHECK(s.n_eval_grad_f == s.iterations);
    CHECK(s.n_eval_g > 0);
    CHECK(s.n_eval_jac_g > 0);
    CHECK(s.n_eval_hessian == 0);
    CHECK(s.wall_time >= s.eval_time);
  }
}

TEST_CASE("The equality-constrained QP reaches its closed-form solution", "[nlopt]") {
  for (const auto& a : algorithms()) {
    INFO(a.label);
    t::EqualityQp p;
    const auto r = NloptSolver(a.options).solve(p);
    INFO(r.stats.status << ", " << r.stats.iterations << " iterations");
    // AUGLAG + LBFGS ends with FAILURE here, at the optimum: its subproblems return the same
    // point, NLopt's outer loop then skips its convergence test and raises the penalty until
    // LBFGS fails. The point returned is its best one.
    if (std::string(a.label) == "auglag + lbfgs")
      CHECK((r.stats.success || r.stats.status == "FAILURE"));
    else
      CHECK(r.stats.success);
    CHECK(r.stats.constraint_violation < 1e-8);
    CHECK(r.stats.objective == Approx(t::EqualityQp::f_star).epsilon(a.rel));
    const double margin = a.rel < 1e-6 ? 1e-6 : 1e-3;
    CHECK(r.solution.x[0] == Approx(0.4).margin(margin));
    CHECK(r.solution.x[1] == Approx(0.6).margin(margin));
    CHECK(r.solution.x[2] == Approx(1).margin(margin));
    CHECK(r.solution.x[3] == Approx(1).margin(margin));
  }
}

TEST_CASE("Two-sided rows, free rows and 1e19 bounds become NLopt's rows", "[nlopt]") {
  for (const auto& a : algorithms()) {
    INFO(a.label);
    TwoSided p;
    const auto r = NloptSolver(a.options).solve(p);
    INFO(r.stats.status);
    CHECK(r.stats.success);
    CHECK(r.stats.objective == Approx(8).epsilon(a.rel));
    CHECK(r.solution.x[0] == Approx(1).margin(1e-3));
    CHECK(r.solution.x[1] == Approx(1).margin(1e-3));
  }
  // The upper row active together with a bound.
  TwoSided p;
  p.x0 = {4, 4};
  p.x_lb = {1.5, -t::inf};
  const auto r = NloptSolver().solve(p);
  CHECK(r.stats.success);
  CHECK(r.solution.x[0] == Approx(1.5).margin(1e-6));
  CHECK(r.solution.x[1] == Approx(0.5).margin(1e-6));
}

TEST_CASE("A bound-constrained problem without constraints", "[nlopt]") {
  t::BoundedRosenbrock p;
  const auto r = NloptSolver({{"ftol_rel", 1e-14}}).solve(p);
  INFO(r.stats.status);
  CHECK(r.stats.success);
  CHECK(r.stats.objective == Approx(0.25).epsilon(1e-6));
  CHECK(r.solution.x[0] == Approx(0.5).margin(1e-8));
}

TEST_CASE("Problems above the size limits are refused before solving", "[nlopt]") {
  Wide small(50);
  const auto ok = NloptSolver().solve(small);
  CHECK(ok.stats.success);
  CHECK(ok.stats.objective == Approx(1.0 / 50).epsilon(1e-6));

  Wide large(2001);
  try {
    (void)NloptSolver().solve(large);
    FAIL("no refusal");
  } catch (const nlopt::ProblemTooLarge& e) {
    const std::string what = e.what();
    CHECK_THAT(what, Catch::Contains("2001 variables") && Catch::Contains("max_variables = 2000"));
  }
  // Raised, a problem solves (a small one: a dense solve at n = 2001 would be slow).
  Wide medium(100);
  CHECK_THROWS_AS(NloptSolver({{"max_variables", 99L}}).solve(medium), nlopt::ProblemTooLarge);
  CHECK(NloptSolver({{"max_variables", 100L}}).solve(medium).stats.success);
  CHECK_THROWS_WITH(NloptSolver({{"max_dense_entries", 99L}}).solve(medium),
                    Catch::Contains("100 x 1 = 100") && Catch::Contains("max_dense_entries"));
}

TEST_CASE("A failed solve still returns its last point", "[nlopt]") {
  SECTION("evaluation limit") {
    t::Hs071 p;
    const auto r = NloptSolver({{"maxeval", 4L}}).solve(p);
    CHECK(r.stats.status == "MAXEVAL_REACHED");
    CHECK_FALSE(r.stats.success);
    REQUIRE(r.solution.x.size() == 4);
    CHECK(r.solution.x != p.x0);
    CHECK(r.stats.objective == Approx([&] {
            double f = 0;
            p.eval_f(r.solution.x, f);
            return f;
          }()));
  }
  SECTION("infeasible") {
    t::Infeasible p;
    const auto r = NloptSolver({{"maxeval", 200L}}).solve(p);
    INFO(r.stats.status);
    CHECK_FALSE(r.stats.success);
    REQUIRE(r.solution.x.size() == 2);
    CHECK(std::isfinite(r.solution.x[0]));
    CHECK(r.stats.constraint_violation > 0.1);
  }
  SECTION("auglag, evaluation limit") {
    t::Hs071 p;
    const auto r = NloptSolver({{"algorithm", std::string("auglag")}, {"maxeval", 30L}}).solve(p);
    CHECK(r.stats.status == "MAXEVAL_REACHED");
    CHECK_FALSE(r.stats.success);
    CHECK(r.solution.x.size() == 4);
  }
}

TEST_CASE("The iteration callback sees each iterate and can stop the solve", "[nlopt]") {
  for (const auto& a : algorithms()) {
    INFO(a.label);
    t::Hs071 p;
    int calls = 0, last = 0;
    const auto r =
        NloptSolver(a.options).solve(p, nullptr, [&](int it, double f, double pr, double du) {
          ++calls;
          last = it;
          CHECK(std::isfinite(f));
          CHECK(pr >= 0);
          CHECK(std::isnan(du));
          return it < 3;
        });
    CHECK(r.stats.status == "FORCED_STOP");
    CHECK_FALSE(r.stats.success);
    CHECK(calls == 3);
    CHECK(last == 3);
    CHECK(r.stats.iterations == 3);
    CHECK(r.solution.x.size() == 4);
  }
  t::Hs071 p;
  CHECK_THROWS_WITH(NloptSolver().solve(p, nullptr,
                                        [](int, double, double, double) -> bool {
                                          throw std::runtime_error("stop here");
                                        }),
                    "stop here");
}

TEST_CASE("A warm start is a primal start", "[nlopt]") {
  t::Hs071 p;
  const auto cold = NloptSolver().solve(p);
  REQUIRE(cold.stats.success);
  nlp::Point w{cold.solution.x, {1, 2}, {}};
  const auto warm = NloptSolver().solve(p, &w);
  CHECK(warm.stats.success);
  CHECK(warm.stats.iterations < cold.stats.iterations);
  CHECK(warm.stats.objective == Approx(t::Hs071::f_star).epsilon(1e-7));
  nlp::Point bad{{1, 2}, {}, {}};
  CHECK_THROWS_AS(NloptSolver().solve(p, &bad), std::invalid_argument);
}

TEST_CASE("Options are checked when they are set", "[nlopt]") {
  NloptSolver s;
  CHECK(std::get<std::string>(s.options().at("algorithm")) == "slsqp");
  CHECK(std::get<long>(s.options().at("max_variables")) == 2000);
  s.set_option("ftol_rel", 1L);  // an integer for a real
  CHECK(std::get<double>(s.options().at("ftol_rel")) == 1.0);
  s.set_option("maxeval", 50.0);  // an integral real for an integer
  CHECK(std::get<long>(s.options().at("maxeval")) == 50);
  auto refused = [&](const char* name, nlp::OptionValue v) {
    try {
      s.set_option(name, v);
    } catch (const nlopt::OptionError& e) {
      CHECK(e.option() == name);
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK_THAT(refused("tol", 1e-8),
             Catch::Contains("unknown NLopt option 'tol'") && Catch::Contains("ftol_rel"));
  CHECK_THAT(refused("algorithm", std::string("cobyla")), Catch::Contains("'slsqp', 'auglag'"));
  CHECK_THAT(refused("ftol_rel", -1.0), Catch::Contains("ftol_rel"));
  CHECK_THAT(refused("maxeval", 2.5), Catch::Contains("an integer"));
  CHECK_THAT(refused("local", true), Catch::Contains("local"));
  CHECK(nlopt::version() == "2.7.1");
}
