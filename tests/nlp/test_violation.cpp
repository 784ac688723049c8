#include <catch2/catch.hpp>

#include <cmath>

#include "belay/nlp/violation.hpp"
#include "test_problems.hpp"

using namespace belay::nlp;

TEST_CASE("Violation of bounds and constraints", "[nlp][violation]") {
  test::Hs071 p;
  SECTION("a feasible point") {
    const std::vector<double> x{1.0, 4.7429994, 3.8211503, 1.3794082};
    const Violation v = violation(p, x);
    CHECK(v.bounds == 0);
    CHECK(v.constraints < 1e-5);
  }
  SECTION("the initial guess violates the equality") {
    const std::vector<double> x{1, 5, 5, 1};  // sum of squares 52, product 25
    const Violation v = violation(p, x);
    CHECK(v.bounds == 0);
    CHECK(v.constraints == Approx(12));
    CHECK(v.worst_constraint == 1);
    CHECK(v.worst_variable == -1);
    CHECK(max_violation(p, x) == Approx(12));
  }
  SECTION("a bound violation") {
    const std::vector<double> x{0.5, 1, 1, 6.5};
    const Violation v = violation(p, x);
    CHECK(v.bounds == Approx(1.5));
    CHECK(v.worst_variable == 3);
    CHECK(v.constraints == Approx(25 - 3.25));  // product 3.25 < 25 beats |1 + 1 + 1 + 42.5 - 40|
    CHECK(v.worst_constraint == 0);
    CHECK(v.max() == Approx(21.75));
  }
}

TEST_CASE("Violation from given values; NaN counts as infinite", "[nlp][violation]") {
  Bounds b{{0}, {1}, {-1, 2}, {1, 2}};
  const std::vector<double> x{0.5};
  const std::vector<double> g{0.0, std::nan("")};
  const Violation v = violation(b, x, g);
  CHECK(std::isinf(v.constraints));
  CHECK(v.worst_constraint == 1);
  const std::vector<double> wrong{1.0, 2.0};
  CHECK_THROWS_AS(violation(b, wrong, g), std::invalid_argument);
}
