// Solving benchmark problems B1 (cart-pole swing-up) and B3 (brachistochrone) transcribed by
// multiple shooting with RK4, with Ipopt (exact Hessian, tol 1e-8).
#include <catch2/catch.hpp>

#include "belay/integrators/rk4.hpp"
#include "belay/ipopt/solver.hpp"
#include "belay/transcriptions/multiple_shooting.hpp"
#include "test_models.hpp"

using namespace belay;
using namespace belay::test;

namespace {

nlp::Result solve(nlp::Problem& problem) {
  ipopt::IpoptSolver solver({{"tol", 1e-8}, {"print_level", 0L}, {"sb", std::string("yes")}});
  return solver.solve(problem);
}

}  // namespace

TEST_CASE("B3 brachistochrone (N = 40, free T) solves to T* = 1.8016", "[transcription][ipopt]") {
  const ocp::Problem pb = brachistochrone_problem(40);
  const auto d =
      transcriptions::MultipleShooting().transcribe(pb, std::make_shared<integrators::Rk4>());
  CHECK(d->nlp().n_var() == 41 * 3 + 40 + 1);
  CHECK(d->nlp().n_con() == 40 * 3);
  const nlp::Result r = solve(d->nlp());
  INFO(r.stats.status);
  REQUIRE(r.stats.success);
  const auto t = d->trajectories(r.solution.x);
  CHECK(t.p[0] == Approx(1.8016).margin(1e-3));
  CHECK(r.stats.objective == Approx(1.8016).margin(1e-3));
  CHECK(t.time.back() == Approx(t.p[0]));
  CHECK(t.x(0, 40) == Approx(10).margin(1e-6));
  CHECK(t.x(1, 40) == Approx(5).margin(1e-6));
  CHECK(r.stats.constraint_violation < 1e-7);
}

TEST_CASE("B1 cart-pole swing-up (N = 100) solves", "[transcription][ipopt]") {
  const ocp::Problem pb = cart_pole_problem(100);
  const auto d =
      transcriptions::MultipleShooting().transcribe(pb, std::make_shared<integrators::Rk4>());
  CHECK(d->nlp().n_var() == 101 * 4 + 100);
  CHECK(d->nlp().n_con() == 100 * 4);
  const nlp::Result r = solve(d->nlp());
  INFO(r.stats.status);
  REQUIRE(r.stats.success);
  CHECK(r.stats.constraint_violation < 1e-7);
  const auto t = d->trajectories(r.solution.x);
  CHECK(t.x(1, 100) == Approx(std::numbers::pi).margin(1e-8));
  for (int k = 0; k < 100; ++k) {
    CHECK(std::abs(t.u(0, k)) <= 20 + 1e-6);
  }
  for (int k = 0; k <= 100; ++k) CHECK(std::abs(t.x(0, k)) <= 2 + 1e-6);
  INFO("objective " << r.stats.objective << ", iterations " << r.stats.iterations);
  CHECK(r.stats.objective > 0);
}
