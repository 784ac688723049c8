#include <catch2/catch.hpp>

#include "belay/nlp/derivative_check.hpp"
#include "test_problems.hpp"

using namespace belay::nlp;

TEST_CASE("Correct derivatives pass", "[nlp][derivatives]") {
  const std::vector<double> x{1.3, 4.1, 3.7, 1.9};
  test::Hs071 hs;
  const auto r = check_derivatives(hs, x);
  INFO(r.summary());
  CHECK(r.ok);
  CHECK(r.gradient.checked);
  CHECK(r.jacobian.checked);
  CHECK(r.hessian.checked);
  CHECK(r.gradient.max_error < 1e-7);
  CHECK(r.jacobian.max_error < 1e-7);
  CHECK(r.hessian.max_error < 1e-7);
  CHECK(r.problems.empty());

  test::EqualityQp qp;  // sparse patterns
  const std::vector<double> y{0.3, -0.2, 2.0, 1.5};
  const auto r2 = check_derivatives(qp, y);
  INFO(r2.summary());
  CHECK(r2.ok);

  test::BoundedRosenbrock rb;  // no constraints
  const std::vector<double> z{-1.2, 1.0};
  CHECK(check_derivatives(rb, z).ok);
}

TEST_CASE("A wrong Jacobian entry is caught and located", "[nlp][derivatives]") {
  test::Hs071 hs;
  hs.jacobian_error = 1e-3;
  const std::vector<double> x{1.3, 4.1, 3.7, 1.9};
  const auto r = check_derivatives(hs, x);
  INFO(r.summary());
  CHECK_FALSE(r.ok);
  CHECK(r.gradient.n_failed == 0);
  CHECK(r.jacobian.n_failed == 1);
  REQUIRE_FALSE(r.jacobian.worst.empty());
  const auto& w = r.jacobian.worst.front();
  CHECK(w.row == 0);
  CHECK(w.col == 2);
  CHECK(w.exact - w.finite_difference == Approx(1e-3).epsilon(1e-3));
  CHECK(w.in_pattern);
  CHECK_THAT(r.summary(), Catch::Contains("(0, 2)") && Catch::Contains("FAIL"));
}

TEST_CASE("A wrong Hessian entry is caught in both triangles", "[nlp][derivatives]") {
  test::Hs071 hs;
  hs.hessian_error = 0.01;
  const std::vector<double> x{1.3, 4.1, 3.7, 1.9};
  const auto r = check_derivatives(hs, x);
  INFO(r.summary());
  CHECK_FALSE(r.ok);
  CHECK(r.jacobian.n_failed == 0);
  CHECK(r.hessian.n_failed == 2);  // (3, 1) and its counterpart (1, 3)
  REQUIRE(r.hessian.worst.size() >= 2);
  const auto a = r.hessian.worst[0], b = r.hessian.worst[1];
  CHECK(std::min(a.row, b.row) == 1);
  CHECK(std::max(a.row, b.row) == 3);
  CHECK(a.row == b.col);
}

TEST_CASE("A nonzero missing from the pattern is reported", "[nlp][derivatives]") {
  test::Hs071 hs;
  // Drop Jacobian entry (1, 3): its values shift, so use a problem whose values follow the pattern.
  struct Missing : test::Hs071 {
    Missing() {
      jac.row.pop_back();
      jac.col.pop_back();
    }
    bool eval_jac_g(std::span<const double> x, std::span<double> v) override {
      std::vector<double> full(8);
      Hs071::eval_jac_g(x, full);
      std::copy(full.begin(), full.begin() + 7, v.begin());
      return true;
    }
  } p;
  const std::vector<double> x{1.3, 4.1, 3.7, 1.9};
  DerivativeCheckOptions o;
  o.hessian = false;
  const auto r = check_derivatives(p, x, o);
  INFO(r.summary());
  CHECK_FALSE(r.ok);
  CHECK_FALSE(r.hessian.checked);
  REQUIRE(r.jacobian.n_failed == 1);
  CHECK(r.jacobian.worst[0].row == 1);
  CHECK(r.jacobian.worst[0].col == 3);
  CHECK_FALSE(r.jacobian.worst[0].in_pattern);
  CHECK_THAT(r.summary(), Catch::Contains("not in pattern"));
}

TEST_CASE("Evaluation failures and bad sizes", "[nlp][derivatives]") {
  test::LogBarrier p;
  const std::vector<double> x{1e-9};  // x - h <= 0
  const auto r = check_derivatives(p, x);
  CHECK_FALSE(r.ok);
  REQUIRE_FALSE(r.problems.empty());
  CHECK_THAT(r.problems[0], Catch::Contains("eval_f failed at x +- h e_0"));

  const std::vector<double> wrong{1, 2};
  CHECK_THROWS_AS(check_derivatives(p, wrong), std::invalid_argument);
  test::Hs071 hs;
  DerivativeCheckOptions o;
  o.lambda = {1.0};
  const std::vector<double> y{1, 2, 3, 4};
  CHECK_THROWS_WITH(check_derivatives(hs, y, o), Catch::Contains("lambda has 1 entries"));
}

TEST_CASE("Given multipliers and sigma are used", "[nlp][derivatives]") {
  test::Hs071 hs;
  hs.hessian_error = 0.01;
  DerivativeCheckOptions o;
  o.sigma = 0;
  o.lambda = {0.0, 0.0};
  o.max_reported = 1;
  const std::vector<double> x{1.3, 4.1, 3.7, 1.9};
  const auto r = check_derivatives(hs, x, o);
  CHECK(r.hessian.n_failed == 2);  // the error does not scale with sigma or lambda
  CHECK(r.hessian.worst.size() == 1);
}
