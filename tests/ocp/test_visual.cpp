// ocp/visual.hpp: the visual descriptions of a model and of a surface, to result.json and back.
#include <catch2/catch.hpp>

#include "belay/ocp/model.hpp"
#include "belay/ocp/term.hpp"
#include "belay/ocp/visual.hpp"

namespace ocp = belay::ocp;
using Catch::Matchers::Contains;
using nlohmann::json;

namespace {
ocp::ModelVisual two_link() {
  ocp::ModelVisual v;
  v.urdf = "<robot name='r'/>";
  v.urdf_source = "r.urdf";
  v.contacts = {{"foot", "foot_link"}};
  v.points = {{"anchor", "anchor_link"}, {"hand", "hand_link"}};
  v.rope = ocp::ModelVisual::Rope{"hand", "anchor"};
  v.base_position = {"q[0]", "q[1]", "q[2]"};
  v.base_quaternion = {"q[3]", "q[4]", "q[5]", "q[6]"};
  v.joint_positions = {"q[7]"};
  return v;
}
}  // namespace

TEST_CASE("visual: a model's description survives result.json", "[ocp][visual]") {
  const ocp::ModelVisual v = two_link();
  const json j = ocp::to_json(v);
  CHECK(j["urdf_source"] == "r.urdf");
  CHECK(j["contacts"][0] == json{{"name", "foot"}, {"frame", "foot_link"}});
  CHECK(j["rope"] == json{{"from", "hand"}, {"to", "anchor"}});
  CHECK(j["joint_positions"] == json::array({"q[7]"}));
  CHECK(ocp::model_visual_from_json(json::parse(j.dump())) == v);

  ocp::ModelVisual no_rope = v;
  no_rope.rope.reset();
  CHECK(ocp::to_json(no_rope)["rope"].is_null());
  CHECK(ocp::model_visual_from_json(ocp::to_json(no_rope)) == no_rope);
}

TEST_CASE("visual: a surface survives result.json", "[ocp][visual]") {
  ocp::Surface s;
  s.normal = {0, 0.6, 0.8};
  s.offset = -0.2;
  CHECK(ocp::to_json(s)["gap"].is_null());
  CHECK(ocp::surface_from_json(ocp::to_json(s)) == s);
  s.gap = std::array<double, 2>{-2.5, -1.5};
  CHECK(ocp::to_json(s)["gap"] == json::array({-2.5, -1.5}));
  CHECK(ocp::surface_from_json(ocp::to_json(s)) == s);
}

TEST_CASE("visual: a malformed block names the member", "[ocp][visual]") {
  json j = ocp::to_json(two_link());
  j.erase("urdf");
  CHECK_THROWS_WITH(ocp::model_visual_from_json(j), Contains("visual.model.urdf must be given"));
  j = ocp::to_json(two_link());
  j["contacts"][0]["frame"] = 3;
  CHECK_THROWS_WITH(ocp::model_visual_from_json(j),
                    Contains("visual.model.contacts[0].frame must be a string"));
  j = ocp::to_json(two_link());
  j["base_quaternion"] = json::array({"q[3]"});
  CHECK_THROWS_WITH(ocp::model_visual_from_json(j),
                    Contains("visual.model.base_quaternion must be a list of 4 state names"));
  CHECK_THROWS_AS(ocp::model_visual_from_json(json::array()), std::invalid_argument);

  json s = ocp::to_json(ocp::Surface{});
  s["normal"] = json::array({1, 0});
  CHECK_THROWS_WITH(ocp::surface_from_json(s, "visual.surfaces[2]"),
                    Contains("visual.surfaces[2].normal must be a list of 3 numbers"));
  s = ocp::to_json(ocp::Surface{});
  s["gap"] = "wide";
  CHECK_THROWS_WITH(ocp::surface_from_json(s), Contains("gap must be null or a list of 2"));
}

TEST_CASE("visual: models and terms publish nothing by default", "[ocp][visual]") {
  struct Point : ocp::Model {
    std::string name() const override { return "point"; }
    ocp::VariableSet states() const override { return {}; }
    ocp::VariableSet controls() const override { return {}; }
    belay::sym::VectorX dynamics(const belay::sym::VectorX& x,
                                 const belay::sym::VectorX&) const override {
      return x;
    }
  };
  struct Nothing : ocp::Term {
    ocp::Placement at = ocp::Placement::all_nodes();
    std::string family() const override { return "nothing"; }
    const ocp::Placement& placement() const override { return at; }
    ocp::TermOutput build(const ocp::Stage&) const override { return {}; }
  };
  CHECK_FALSE(Point().visual());
  CHECK_FALSE(Nothing().surface());
}
