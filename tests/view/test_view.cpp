// belay view's data (apps/belay/view/scene.hpp): the visuals of a URDF, their world poses against
// models/rbd's forward kinematics and against the rope-biped's geometry worked out by hand, the
// page data of a rope-biped and of a cart-pole result (wall, gap, forces, held poses) from their
// "visual" blocks, results without one, the page assembly, and bad input. (The test links the
// rope-biped model only to compare with what it describes; belay view itself does not.)
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <Eigen/Geometry>

#include "belay/models/floating_base.hpp"
#include "belay/rbd.hpp"
#include "scene.hpp"

using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using nlohmann::json;
namespace view = belay::view;
namespace rbd = belay::rbd;

namespace {

const std::string data_dir = BELAY_VIEW_TEST_DATA;

// The robot the rope-biped model describes (what belay solve writes into result.json).
view::Robot rope_biped() {
  const auto v = belay::models::RopeBiped().visual();
  REQUIRE(v);
  return view::make_robot(*v);
}

const view::Visual& visual_of(const view::Robot& r, const std::string& link) {
  for (const auto& v : r.visuals)
    if (v.link == link) return v;
  FAIL("no visual of link " << link);
  return r.visuals.front();
}

std::size_t index_of(const view::Robot& r, const std::string& link) {
  for (std::size_t i = 0; i < r.visuals.size(); ++i)
    if (r.visuals[i].link == link) return i;
  FAIL("no visual of link " << link);
  return 0;
}

// urdfdom keeps colours as floats.
bool same_colour(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  for (int i = 0; i < 4; ++i)
    if (std::abs(a[i] - b[i]) > 1e-6) return false;
  return true;
}

void check_pose(const rbd::SE3<double>& a, const rbd::SE3<double>& b, double tol = 1e-12) {
  CHECK((a.p - b.p).norm() < tol);
  CHECK((a.R - b.R).norm() < tol);
}

// A random rope-biped configuration with a unit quaternion.
Eigen::VectorXd random_q(const rbd::Model& m, std::mt19937& rng) {
  Eigen::VectorXd q = rbd::random_configuration(m, rng);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 3; ++i) q[i] = u(rng);
  return rbd::normalize(m, q);
}

json fixture(const std::string& name) {
  return view::load_result(data_dir + "/" + name);
}

const char* one_link_urdf = R"(<?xml version="1.0"?>
<robot name="one">
  <material name="red"><color rgba="1 0 0 0.5"/></material>
  <link name="body">
    <inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual>
      <origin xyz="0.1 0.2 0.3" rpy="0 0 1.5707963267948966"/>
      <geometry><box size="1 2 3"/></geometry>
      <material name="red"/>
    </visual>
    <visual>
      <geometry><mesh filename="package://one/body.stl" scale="2 2 2"/></geometry>
    </visual>
  </link>
</robot>)";

}  // namespace

TEST_CASE("view: the rope-biped's URDF visuals", "[view]") {
  const view::Robot r = rope_biped();
  REQUIRE(r.visuals.size() == 7);
  const auto& body = visual_of(r, "base_link");
  CHECK(body.shape == view::Visual::Shape::Box);
  CHECK(body.size.isApprox(Eigen::Vector3d(0.3, 0.4, 0.6)));
  CHECK(same_colour(body.rgba, {0.1, 0.2, 0.8, 1.0}));
  const auto& foot = visual_of(r, "left_foot");
  CHECK(foot.shape == view::Visual::Shape::Sphere);
  CHECK_THAT(foot.size[0], WithinAbs(0.1, 1e-15));
  const auto& rope = visual_of(r, "rope_link2");
  CHECK(rope.shape == view::Visual::Shape::Cylinder);
  CHECK(rope.size.isApprox(Eigen::Vector3d(0.01, 0.01, 0.26)));
  CHECK(same_colour(rope.rgba, {1.0, 0.55, 0.0, 1.0}));
  CHECK(r.model.frame(body.frame).name == "base_link");
  CHECK(r.model.frame(body.frame).type == rbd::FrameType::Body);
}

TEST_CASE("view: visual poses equal rbd's forward kinematics", "[view]") {
  const view::Robot r = rope_biped();
  const rbd::Model& m = r.model;
  rbd::Data<double> data(m), reference(m);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_q(m, rng);
    const auto poses = view::visual_poses(m, data, r.visuals, q);
    REQUIRE(poses.size() == r.visuals.size());
    rbd::forward_kinematics(m, reference, q);
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const auto& v = r.visuals[i];
      const rbd::FrameIndex f = m.frame_id(v.link, rbd::FrameType::Body);
      INFO("trial " << trial << ", link " << v.link);
      check_pose(poses[i], rbd::frame_placement(m, reference, f) * v.origin);
    }
    // and against the rope-biped's kinematics by hand (docs/rope_biped.md §3.2: legs are x, y, z
    // sliders from the body centre, y offsets +-0.15, z offset -0.5; the rope's second link slides
    // by q[16])
    const Eigen::Vector3d p = q.head<3>();
    const Eigen::Matrix3d R = Eigen::Quaterniond(q[6], q[3], q[4], q[5]).toRotationMatrix();
    check_pose(poses[index_of(r, "base_link")], rbd::SE3<double>(R, p));
    const Eigen::Vector3d left = p + R * Eigen::Vector3d(q[7], 0.15 + q[8], -0.5 + q[9]);
    const Eigen::Vector3d right = p + R * Eigen::Vector3d(q[10], -0.15 + q[11], -0.5 + q[12]);
    CHECK((poses[index_of(r, "left_foot")].p - left).norm() < 1e-12);
    CHECK((poses[index_of(r, "right_foot")].p - right).norm() < 1e-12);
    const Eigen::Matrix3d Rrope = R * (Eigen::AngleAxisd(q[13], Eigen::Vector3d::UnitX()) *
                                       Eigen::AngleAxisd(q[14], Eigen::Vector3d::UnitY()) *
                                       Eigen::AngleAxisd(q[15], Eigen::Vector3d::UnitZ()))
                                          .toRotationMatrix();
    const Eigen::Vector3d anchor = p + Rrope * Eigen::Vector3d(0, 0, 0.26 + q[16]);
    CHECK((poses[index_of(r, "rope_anchor")].p - anchor).norm() < 1e-12);
    check_pose(poses[index_of(r, "rope_link2")],
               rbd::SE3<double>(Rrope, p + Rrope * Eigen::Vector3d(0, 0, 0.13 + q[16])));
  }
}

TEST_CASE("view: a visual's origin, material and a mesh fallback", "[view]") {
  const view::Robot r = view::make_robot(one_link_urdf, "<one>", {}, {});
  REQUIRE(r.visuals.size() == 2);
  const auto& box = r.visuals[0];
  CHECK(same_colour(box.rgba, {1, 0, 0, 0.5}));
  CHECK(box.size.isApprox(Eigen::Vector3d(1, 2, 3)));
  const auto& mesh = r.visuals[1];
  CHECK(mesh.shape == view::Visual::Shape::Mesh);
  CHECK(mesh.mesh == "package://one/body.stl");
  CHECK(mesh.size.isApprox(Eigen::Vector3d(0.1, 0.1, 0.1)));
  CHECK(same_colour(mesh.rgba, {0.7, 0.7, 0.7, 1.0}));
  // base at (1, 0, 0) turned by 90 degrees about x; the box's origin turns 90 degrees about z
  Eigen::VectorXd q(7);
  q << 1, 0, 0, std::sin(M_PI / 4), 0, 0, std::cos(M_PI / 4);
  rbd::Data<double> data(r.model);
  const auto poses = view::visual_poses(r.model, data, r.visuals, q);
  const Eigen::Matrix3d Rx =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d Rz =
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  check_pose(
      poses[0],
      rbd::SE3<double>(Rx * Rz, Eigen::Vector3d(1, 0, 0) + Rx * Eigen::Vector3d(0.1, 0.2, 0.3)),
      1e-12);
}

TEST_CASE("view: drawable configurations have a unit quaternion", "[view]") {
  const view::Robot r = rope_biped();
  Eigen::VectorXd q = rbd::neutral(r.model);
  q.segment<4>(3) << 0, 0, 0, 2;
  q[16] = 1.5;
  const Eigen::VectorXd d = view::drawable_configuration(r.model, q);
  CHECK(d.segment<4>(3).isApprox(Eigen::Vector4d(0, 0, 0, 1)));
  CHECK(d[16] == 1.5);
  q.segment<4>(3).setZero();
  CHECK(
      view::drawable_configuration(r.model, q).segment<4>(3).isApprox(Eigen::Vector4d(0, 0, 0, 1)));
}

TEST_CASE("view: the page data of a rope-biped result", "[view]") {
  const json result = fixture("mini_jump.json");
  std::string why;
  const auto robot = view::find_robot(result, data_dir + "/mini_jump.json", "", why);
  REQUIRE(robot);
  CHECK(why.empty());
  CHECK(robot->urdf_source == "rope_biped.urdf (bundled)");
  const json d = view::view_data(result, "mini_jump.json", robot, why);
  CHECK(d["format"] == "belay-view/1");
  CHECK(d["title"] == "mini_jump");
  CHECK(d["model"] == "rope_biped");
  const std::size_t n = result["time"].size();
  REQUIRE(n == 12);
  CHECK(d["time"].size() == n);
  CHECK(d["schedule"].size() == 3);
  const json& s = d["scene"];
  REQUIRE(s.is_object());
  CHECK(s["visuals"].size() == 7);
  REQUIRE(s["poses"].size() == n);
  // every node's poses are the visuals' poses at the node's configuration (unit quaternion)
  rbd::Data<double> data(robot->model);
  for (std::size_t k = 0; k < n; ++k) {
    Eigen::VectorXd q(robot->model.nq());
    for (int i = 0; i < q.size(); ++i)
      q[i] = result["states"]["q[" + std::to_string(i) + "]"][k].get<double>();
    const auto poses = view::visual_poses(robot->model, data, robot->visuals,
                                          view::drawable_configuration(robot->model, q));
    REQUIRE(s["poses"][k].size() == 7 * poses.size());
    for (std::size_t v = 0; v < poses.size(); ++v) {
      const Eigen::Quaterniond r(poses[v].R);
      for (int c = 0; c < 3; ++c)
        CHECK_THAT(s["poses"][k][7 * v + c].get<double>(), WithinAbs(poses[v].p[c], 1e-6));
      // the same rotation (q and -q are one)
      const Eigen::Quaterniond got(
          s["poses"][k][7 * v + 6].get<double>(), s["poses"][k][7 * v + 3].get<double>(),
          s["poses"][k][7 * v + 4].get<double>(), s["poses"][k][7 * v + 5].get<double>());
      CHECK_THAT(std::abs(got.dot(r)), WithinAbs(1.0, 1e-5));
    }
  }
  // contacts with their forces, one per interval; the rope from the master point to the anchor
  REQUIRE(s["contacts"].size() == 3);
  CHECK(s["contacts"][0]["name"] == "left");
  CHECK(s["contacts"][0]["control"] == "F_left");
  CHECK(s["contacts"][0]["positions"].size() == n);
  CHECK(s["contacts"][0]["forces"].size() == n - 1);
  CHECK_THAT(s["contacts"][0]["forces"][0][0].get<double>(),
             WithinAbs(result["controls"]["F_left[0]"][0].get<double>(), 1e-6));
  // the rope's arrows have their own scale: the largest force of each kind is 0.5 m long
  const json& rope_contact = s["contacts"][2];
  CHECK(rope_contact["name"] == "rope");
  CHECK_THAT(rope_contact.at("scale").get<double>() * rope_contact.at("max_force").get<double>(),
             WithinAbs(0.5, 1e-12));
  const double feet = std::max(s["contacts"][0]["max_force"].get<double>(),
                               s["contacts"][1]["max_force"].get<double>());
  CHECK(s["contacts"][0]["scale"] == s["contacts"][1]["scale"]);
  CHECK_THAT(s["contacts"][0]["scale"].get<double>() * feet, WithinAbs(0.5, 1e-12));
  REQUIRE(s["rope"].is_object());
  CHECK(s["rope"]["to"].size() == n);
  for (int c = 0; c < 3; ++c)
    CHECK_THAT(
        s["rope"]["to"][0][c].get<double>(),
        WithinAbs(s["poses"][0][7 * index_of(*robot, "rope_anchor") + c].get<double>(), 1e-9));
  // the wall of the contact_surface terms: x = 0.15, no gap
  REQUIRE(s["wall"].is_object());
  CHECK(s["wall"]["normal"] == json::array({1.0, 0.0, 0.0}));
  CHECK_THAT(s["wall"]["offset"].get<double>(), WithinAbs(-0.15, 1e-15));
  CHECK(s["wall"]["gap"].is_null());
  // plots: q labelled by the URDF's joints, forces per interval
  bool found_q = false, found_force = false;
  for (const json& g : d["groups"]) {
    if (g["name"] == "q") {
      found_q = true;
      CHECK(g["components"].size() == 17);
      CHECK(g["components"][7]["label"] == "left_leg_x");
      CHECK(g["components"][10]["name"] == "q[10]");
    }
    if (g["name"] == "F_left") {
      found_force = true;
      CHECK(g["per_interval"] == true);
      CHECK(g["components"][0]["values"].size() == n - 1);
    }
  }
  CHECK(found_q);
  CHECK(found_force);
}

TEST_CASE("view: a configuration the states hold only through a quantity", "[view]") {
  // The floating base with orientation: mrp has no quaternion states; its visual block names the
  // components of the quantity base_quaternion instead, which the viewer reads from the result's
  // quantities. The same result rewritten that way gives the same poses.
  const json result = fixture("mini_jump.json");
  json mrp = result;
  json rho = json::array();
  const std::size_t n = result["time"].size();
  for (std::size_t k = 0; k < n; ++k) {
    json row = json::array();
    for (int i = 3; i < 7; ++i) row.push_back(result["states"]["q[" + std::to_string(i) + "]"][k]);
    rho.push_back(row);
  }
  for (int i = 3; i < 7; ++i) mrp["states"].erase("q[" + std::to_string(i) + "]");
  mrp["quantities"]["base_quaternion"] = rho;
  mrp["visual"]["model"]["base_quaternion"] = {"base_quaternion[0]", "base_quaternion[1]",
                                               "base_quaternion[2]", "base_quaternion[3]"};
  std::string why;
  const auto robot = view::find_robot(mrp, data_dir + "/mini_jump.json", "", why);
  REQUIRE(robot);
  const auto robot_q = view::find_robot(result, data_dir + "/mini_jump.json", "", why);
  const json a = view::view_data(mrp, "mini_jump.json", robot, why);
  const json b = view::view_data(result, "mini_jump.json", robot_q, why);
  CHECK(a["scene"]["poses"] == b["scene"]["poses"]);
  // Neither a state nor a quantity: the message names the component.
  mrp["quantities"].erase("base_quaternion");
  CHECK_THROWS_WITH(view::view_data(mrp, "mini_jump.json", robot, why),
                    Contains("base_quaternion[0]"));
}

TEST_CASE("view: a gap, a moved wall and non-finite nodes", "[view]") {
  json result = fixture("mini_jump.json");
  REQUIRE(result["visual"]["surfaces"].size() >= 2);
  // the first surface gives the wall, the first gap of any of them the gap
  result["visual"]["surfaces"][0] = {
      {"normal", {2.0, 0.0, 0.0}}, {"offset", -0.5}, {"gap", nullptr}};
  result["visual"]["surfaces"][1]["gap"] = {-2.5, -1.5};
  result["states"]["q[3]"][4] = nullptr;
  std::string why;
  const auto robot = view::find_robot(result, "r.json", "", why);
  const json d = view::view_data(result, "r.json", robot, why);
  const json& wall = d["scene"]["wall"];
  CHECK(wall["gap"] == json::array({-2.5, -1.5}));
  CHECK(wall["normal"] == json::array({1.0, 0.0, 0.0}));
  CHECK_THAT(wall["offset"].get<double>(), WithinAbs(-0.25, 1e-15));
  CHECK(d["scene"]["poses"][4] == d["scene"]["poses"][3]);
  REQUIRE(d["notes"].size() == 1);
  CHECK_THAT(d["notes"][0].get<std::string>(), Contains("first: node 4"));
}

TEST_CASE("view: a model without URDF gets the plots only", "[view]") {
  const json result = fixture("cart_pole.json");
  std::string why;
  const auto robot = view::find_robot(result, "cart_pole.json", "", why);
  CHECK_FALSE(robot);
  CHECK(why == "model 'cart_pole' has no URDF");
  const json d = view::view_data(result, "cart_pole.json", robot, why);
  CHECK(d["scene"].is_null());
  CHECK(d["no_scene_reason"] == why);
  std::vector<std::string> names;
  for (const json& g : d["groups"]) names.push_back(g["name"]);
  CHECK(names == std::vector<std::string>{"dq1", "dq2", "q1", "q2", "u", "energy"});
}

TEST_CASE("view: a result older than visual descriptions", "[view]") {
  json result = fixture("mini_jump.json");
  result.erase("visual");
  std::string why;
  CHECK_FALSE(view::find_robot(result, "out/result.json", "", why));
  CHECK_THAT(why, Contains("no visual description of its model") && Contains("older belay") &&
                      Contains("--urdf"));
  const json d = view::view_data(result, "r.json", std::nullopt, why);
  CHECK(d["scene"].is_null());
  CHECK(d["no_scene_reason"] == why);
  // an explicit URDF is drawn from q[0..nq-1]; one that does not fit the states is bad input
  const std::string pendulum = std::string(BELAY_CLI_DATA) + "/pendulum.urdf";
  const auto robot = view::find_robot(result, "out/result.json", pendulum, why);
  REQUIRE(robot);
  CHECK(robot->configuration.empty());
  CHECK(robot->contacts.empty());
  CHECK_THROWS_WITH(view::view_data(result, "r.json", robot, ""),
                    Contains("the states have q[9] and more") && Contains("nq = 9"));
}

TEST_CASE("view: the model's description decides what is drawn", "[view]") {
  json result = fixture("mini_jump.json");
  std::string why;
  // a model whose description failed says why
  result["visual"] = {
      {"model", nullptr}, {"surfaces", json::array()}, {"model_error", "cannot read robot.urdf"}};
  CHECK_FALSE(view::find_robot(result, "r.json", "", why));
  CHECK(why == "the model's visual description failed: cannot read robot.urdf");
  // the configuration comes from the states the model names
  result = fixture("mini_jump.json");
  auto v = belay::ocp::model_visual_from_json(result["visual"]["model"]);
  const view::Robot robot = view::make_robot(v);
  CHECK(robot.configuration.size() == 17);
  CHECK(robot.configuration[3] == "q[3]");
  REQUIRE(robot.rope);
  CHECK(robot.rope->to == "anchor");
  // descriptions that do not fit their URDF
  auto bad = v;
  bad.joint_positions.pop_back();
  CHECK_THROWS_WITH(view::make_robot(bad),
                    Contains("16 configuration states") && Contains("nq = 17"));
  bad = v;
  bad.rope->to = "nowhere";
  CHECK_THROWS_WITH(view::make_robot(bad), Contains("the rope's end 'nowhere'"));
  result["visual"]["model"]["contacts"] = "left";
  CHECK_THROWS_WITH(view::find_robot(result, "r.json", "", why),
                    Contains("visual.model.contacts must be a list"));
  // with --urdf, the described points that the other URDF has are kept
  result = fixture("mini_jump.json");
  const std::string urdf = std::string(BELAY_CLI_DATA) + "/pendulum.urdf";
  const auto other = view::find_robot(result, "r.json", urdf, why);
  REQUIRE(other);
  CHECK(other->urdf_source == urdf);
  CHECK(other->contacts.size() <= 3);
}

TEST_CASE("view: bad input", "[view]") {
  CHECK_THROWS_AS(view::load_result(data_dir + "/no_such.json"), std::invalid_argument);
  CHECK_THROWS_WITH(view::load_result(data_dir + "/no_such.json"),
                    Contains("no_such.json: cannot open"));
  CHECK_THROWS_WITH(view::load_result(data_dir + "/corrupt.json"),
                    Contains("corrupt.json: not JSON"));
  CHECK_THROWS_WITH(view::load_result(data_dir + "/not_a_result.json"),
                    Contains("not a belay result"));
  CHECK_THROWS_WITH(view::load_result(data_dir), Contains("is a directory"));
  json result = fixture("cart_pole.json");
  std::string why;
  result.erase("states");
  CHECK_THROWS_WITH(view::view_data(result, "x.json", std::nullopt, ""),
                    Contains("x.json: the result has no states"));
  result = fixture("mini_jump.json");
  result["states"].erase("q[16]");
  const auto robot = view::find_robot(result, "x.json", "", why);
  CHECK_THROWS_WITH(view::view_data(result, "x.json", robot, ""),
                    Contains("the states have no q[16]"));
  result = fixture("mini_jump.json");
  result["time"][3] = 0.0;
  CHECK_THROWS_WITH(view::view_data(result, "x.json", robot, ""), Contains("decrease at node 3"));
  CHECK_THROWS_WITH(view::find_robot(result, "x.json", "/no/such.urdf", why),
                    Contains("/no/such.urdf: cannot open"));
  CHECK_THROWS_WITH(view::make_robot("<robot name='x'><link name='a'/></robot", "<bad>", {}, {}),
                    Contains("<bad>"));
  CHECK_THROWS_WITH(view::make_robot(one_link_urdf, "<one>", {{"left", "no_frame"}}, {}),
                    Contains("no frame 'no_frame'"));
}

TEST_CASE("view: the page is assembled with its data and script escaped", "[view]") {
  const std::string tpl =
      "<title>{{BELAY_VIEW_TITLE}}</title><script type=\"application/json\">"
      "{{BELAY_VIEW_DATA}}</script><script>{{BELAY_VIEW_SCRIPT}}</script>";
  const json data = {{"title", "a<b>&\"c\""}, {"text", "</script><!-- {{BELAY_VIEW_SCRIPT}}"}};
  const std::string page = view::assemble_page(tpl, "var s = '</SCRIPT>';", data);
  CHECK_THAT(page, Contains("<title>a&lt;b&gt;&amp;&quot;c&quot;</title>"));
  CHECK_THAT(page, Contains("\\u003c/script>\\u003c!-- {{BELAY_VIEW_SCRIPT}}"));
  CHECK_THAT(page, Contains("<script>var s = '<\\/SCRIPT>';</script>"));
  // the escaped JSON reads back as the data
  const auto a = page.find("application/json\">") + 18;
  CHECK(json::parse(page.substr(a, page.find("</script>", a) - a)) == data);
  CHECK_THROWS_WITH(view::assemble_page("<html></html>", "", data),
                    Contains("{{BELAY_VIEW_TITLE}}"));
}
