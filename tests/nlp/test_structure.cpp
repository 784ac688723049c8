#include <catch2/catch.hpp>

#include "belay/nlp/structure.hpp"
#include "test_problems.hpp"

using namespace belay::nlp;

TEST_CASE("Bounds::of reads every bound", "[nlp][structure]") {
  test::Hs071 p;
  const Bounds b = Bounds::of(p);
  CHECK(b.x_lb == std::vector<double>{1, 1, 1, 1});
  CHECK(b.x_ub == std::vector<double>{5, 5, 5, 5});
  CHECK(b.g_lb == std::vector<double>{25, 40});
  CHECK(b.g_ub[0] == test::inf);
}

TEST_CASE("A well-formed problem has no structure problems", "[nlp][structure]") {
  test::Hs071 a;
  test::EqualityQp b;
  test::BoundedRosenbrock c;
  CHECK(structure_problems(a).empty());
  CHECK(structure_problems(b).empty());
  CHECK(structure_problems(c).empty());
  CHECK_NOTHROW(check_structure(a));
}

TEST_CASE("Malformed patterns and bounds are explained", "[nlp][structure]") {
  test::EqualityQp p;
  p.hess.row = {0, 0, 2, 3};  // (0, 1) is above the diagonal
  p.hess.col = {0, 1, 2, 3};
  p.jac.col[3] = 4;  // out of range
  p.x_lb[0] = 2;
  p.x_ub[0] = 1;
  const auto problems = structure_problems(p);
  REQUIRE(problems.size() == 3);
  CHECK_THAT(problems[0], Catch::Contains("Jacobian entry 3 at (1, 4) is outside 2 x 4"));
  CHECK_THAT(problems[1], Catch::Contains("above the diagonal"));
  CHECK_THAT(problems[2], Catch::Contains("variable bounds 0: lower 2 > upper 1"));
  CHECK_THROWS_WITH(check_structure(p),
                    Catch::Contains("malformed NLP") && Catch::Contains("outside"));

  p.jac.rows = 3;
  CHECK_THAT(structure_problems(p)[0],
             Catch::Contains("Jacobian pattern is 3 x 4, expected 2 x 4"));
}

TEST_CASE("The number of messages is limited", "[nlp][structure]") {
  test::Hs071 p;
  for (auto& c : p.hess.col) c = 7;
  const auto problems = structure_problems(p, 3);
  REQUIRE(problems.size() == 4);
  CHECK(problems.back() == "... and 7 more");
}
