#include <catch2/catch.hpp>

#include "belay/ocp/variables.hpp"

using belay::ocp::VariableSet;
using Catch::Matchers::Contains;

TEST_CASE("VariableSet: components, lookup, vectors") {
  VariableSet s;
  REQUIRE(s.add("x", -1, 1, 0.5) == 0);
  REQUIRE(s.add_vector("q", 3, -2, 2) == 1);
  REQUIRE(s.size() == 4);
  CHECK(s[0].guess == 0.5);
  CHECK(s.index("q[1]") == 2);
  CHECK(s.find("nope") == -1);
  CHECK(s.indices("q") == std::vector<int>{1, 2, 3});
  CHECK(s.indices("x") == std::vector<int>{0});
  CHECK(s.names() == std::vector<std::string>{"x", "q[0]", "q[1]", "q[2]"});
}

TEST_CASE("VariableSet: bad components are refused with their name") {
  VariableSet s;
  s.add("x");
  REQUIRE_THROWS_WITH(s.add("x"), Contains("duplicate") && Contains("'x'"));
  REQUIRE_THROWS_WITH(s.add("y", 2, 1), Contains("'y'") && Contains("lower bound"));
  REQUIRE_THROWS_WITH(s.add("z", 0, 1, std::nan("")), Contains("'z'") && Contains("NaN"));
  REQUIRE_THROWS_WITH(s.index("w"), Contains("'w'") && Contains("x"));
}
