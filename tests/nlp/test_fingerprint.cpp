// nlp::fingerprint: equal for equal NLPs, different when a bound, the guess, a pattern or a
// derivative value changes.
#include <catch2/catch.hpp>

#include "belay/nlp/fingerprint.hpp"
#include "test_problems.hpp"

using namespace belay::nlp;

TEST_CASE("fingerprint: the same NLP, the same number", "[nlp][fingerprint]") {
  test::Hs071 a, b;
  CHECK(fingerprint(a) == fingerprint(b));
  CHECK(fingerprint(a) == fingerprint(a));  // evaluating does not change it
  CHECK(fingerprint_hex(a).size() == 16);
}

TEST_CASE("fingerprint: what a solve depends on changes it", "[nlp][fingerprint]") {
  test::Hs071 ref;
  const auto base = fingerprint(ref);
  SECTION("a variable bound") {
    test::Hs071 p;
    p.x_ub[2] = 5.5;
    CHECK(fingerprint(p) != base);
  }
  SECTION("a row bound") {
    test::Hs071 p;
    p.g_lb[0] = 25.0000001;
    CHECK(fingerprint(p) != base);
  }
  SECTION("the guess") {
    test::Hs071 p;
    p.x0[0] = 1.0000000001;
    CHECK(fingerprint(p) != base);
  }
  SECTION("a Jacobian value, by 1e-12") {
    test::Hs071 p;
    p.jacobian_error = 1e-12;
    CHECK(fingerprint(p) != base);
  }
  SECTION("a Hessian value") {
    test::Hs071 p;
    p.hessian_error = 1e-12;
    CHECK(fingerprint(p) != base);
  }
  SECTION("a pattern") {
    test::Hs071 p;
    std::swap(p.jac.col[0], p.jac.col[1]);
    CHECK(fingerprint(p) != base);
  }
}
