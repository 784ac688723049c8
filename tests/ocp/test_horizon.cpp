#include <catch2/catch.hpp>

#include "belay/ocp/horizon.hpp"
#include "belay/ocp/term.hpp"

using namespace belay::ocp;
using Catch::Matchers::Contains;

TEST_CASE("Horizon: validation of each time mode") {
  Horizon h;
  h.intervals = 10;
  h.T = 2;
  REQUIRE_NOTHROW(h.validate());
  CHECK(h.nodes() == 11);
  h.intervals = 0;
  REQUIRE_THROWS_WITH(h.validate(), Contains("at least one interval"));
  h.intervals = 10;
  h.mode = TimeMode::free;
  h.T_min = 0.5;
  h.T_max = 0.2;
  REQUIRE_THROWS_WITH(h.validate(), Contains("T_min > T_max"));
  h.T_max = 10;
  REQUIRE_NOTHROW(h.validate());
  h.mode = TimeMode::per_interval;
  h.dt_min = 0.01;
  h.dt_max = 0.03;
  h.dt_guess = 0.05;
  REQUIRE_THROWS_WITH(h.validate(), Contains("dt guess"));
  h.dt_guess = 0.01;
  REQUIRE_NOTHROW(h.validate());
}

TEST_CASE("Schedule: spans, nodes of actions, final node") {
  Schedule s;
  s.append("D", 2);
  s.append("F", 3);
  s.append("D", 2);
  CHECK(s.intervals() == 7);
  CHECK(s.actions() == std::vector<std::string>{"D", "F"});
  CHECK(s.nodes_of("F", true, 7) == std::vector<int>{2, 3, 4});
  CHECK(s.nodes_of("D", true, 7) == std::vector<int>{0, 1, 5, 6, 7});
  CHECK(s.nodes_of("D", false, 7) == std::vector<int>{0, 1, 5, 6});
  CHECK(s.action_at(4) == "F");
  CHECK(s.action_at(9).empty());
  REQUIRE_THROWS_WITH(s.append("X", 0), Contains("'X'"));
}

TEST_CASE("Placement: every kind resolves to the right nodes") {
  Schedule s;
  s.append("L", 2);
  s.append("R", 2);
  CHECK(Placement::all_nodes().resolve(4, s).size() == 5);
  CHECK(Placement::initial().resolve(4, s) == std::vector<int>{0});
  CHECK(Placement::final_node().resolve(4, s) == std::vector<int>{4});
  CHECK(Placement::intervals().resolve(4, s) == std::vector<int>{0, 1, 2, 3});
  CHECK(Placement::range(1, -2).resolve(4, s) == std::vector<int>{1, 2, 3});
  CHECK(Placement::of_action("R").resolve(4, s) == std::vector<int>{2, 3, 4});
  CHECK(Placement::of_action("R", false).resolve(4, s) == std::vector<int>{2, 3});
  CHECK(Placement::of_action("R,L").resolve(4, s) == std::vector<int>{0, 1, 2, 3, 4});
  CHECK(Placement::of_action("L,R", false).resolve(4, s) == std::vector<int>{0, 1, 2, 3});
  REQUIRE_THROWS_WITH(Placement::of_action("L,F").resolve(4, s), Contains("'F'"));
  REQUIRE_THROWS_WITH(Placement::range(2, 9).resolve(4, s), Contains("outside the horizon"));
  REQUIRE_THROWS_WITH(Placement::of_action("F").resolve(4, s), Contains("'F'") && Contains("L, R"));
}
