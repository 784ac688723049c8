#include <catch2/catch.hpp>

#include <chrono>
#include <thread>

#include "belay/nlp/timed_problem.hpp"
#include "test_problems.hpp"

using namespace belay::nlp;

namespace {

// Sleeps in eval_f so that the time is measurable.
class Slow : public test::Hs071 {
 public:
  bool eval_f(std::span<const double> x, double& f) override {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    return Hs071::eval_f(x, f);
  }
  bool eval_g(std::span<const double>, std::span<double>) override { return false; }
};

}  // namespace

TEST_CASE("TimedProblem counts and times evaluations", "[nlp][timed]") {
  Slow inner;
  TimedProblem p(inner);
  CHECK(p.n_var() == 4);
  CHECK(p.n_con() == 2);
  CHECK(&p.jacobian_pattern() == &inner.jacobian_pattern());

  std::vector<double> x(4), grad(4), g(2), jac(8), hess(10), lambda{1, 1};
  p.initial_guess(x);
  CHECK(x == std::vector<double>{1, 5, 5, 1});
  double f = 0;
  CHECK(p.eval_f(x, f));
  CHECK(f == Approx(16));
  CHECK(p.eval_f(x, f));
  CHECK(p.eval_grad_f(x, grad));
  CHECK_FALSE(p.eval_g(x, g));
  CHECK(p.eval_jac_g(x, jac));
  CHECK(p.eval_hessian(x, 1.0, lambda, hess));

  const auto& c = p.counters();
  CHECK(c.n_eval_f == 2);
  CHECK(c.n_eval_grad_f == 1);
  CHECK(c.n_eval_g == 1);
  CHECK(c.n_eval_jac_g == 1);
  CHECK(c.n_eval_hessian == 1);
  CHECK(c.n_failed == 1);
  CHECK(c.eval_time >= 0.004);

  Stats stats;
  p.write_to(stats);
  CHECK(stats.eval_time == c.eval_time);
  CHECK(stats.n_eval_f == 2);
  CHECK(stats.n_eval_hessian == 1);

  p.reset();
  CHECK(p.counters().n_eval_f == 0);
  CHECK(p.counters().eval_time == 0);
}

TEST_CASE("TimedProblem passes set_threads to the problem it wraps", "[nlp][timed][threads]") {
  // Hs071 keeps nlp::Problem's default (one thread); a problem that records the request shows
  // that the wrapper forwards it and returns the inner answer.
  test::Hs071 plain;
  CHECK(TimedProblem(plain).set_threads(4) == 1);
  struct Threaded : test::Hs071 {
    int asked = 0;
    int set_threads(int n) override {
      asked = n;
      return n - 1;
    }
  } threaded;
  CHECK(TimedProblem(threaded).set_threads(3) == 2);
  CHECK(threaded.asked == 3);
}
