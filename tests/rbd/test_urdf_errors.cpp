// Errors: bad URDFs, unsupported joints, bad trees, bad arguments.
#include <catch2/catch.hpp>

#include "test_models.hpp"

using namespace belay::rbd;
using Catch::Matchers::Contains;

namespace {

std::string robot(const std::string& body) {
  return "<robot name=\"r\">" + body + "</robot>";
}

std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child) {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
         "\"/><child link=\"" + child +
         "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"1\" "
         "velocity=\"1\"/></joint>";
}

std::string mk_link(const std::string& name, const std::string& mass = "1") {
  return "<link name=\"" + name + "\"><inertial><mass value=\"" + mass +
         "\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" "
         "izz=\"1\"/></inertial></link>";
}

void expect_model_error(const std::string& xml, const std::vector<std::string>& fragments,
                        const UrdfOptions& options = {}) {
  try {
    build_model_from_urdf_string(xml, options, "bad.urdf");
    FAIL("no exception for " << xml);
  } catch (const ModelError& e) {
    const std::string msg = e.what();
    INFO("message: " << msg);
    CHECK_THAT(msg, Contains("bad.urdf"));
    for (const std::string& f : fragments) CHECK_THAT(msg, Contains(f));
  }
}

}  // namespace

TEST_CASE("URDF errors name the source, the element and the reason", "[rbd][urdf][errors]") {
  SECTION("not XML") {
    expect_model_error("<robot name=\"r\"><link name=\"a\">", {"does not parse"});
  }
  SECTION("not a robot") {
    expect_model_error("<foo/>", {"does not parse"});
  }
  SECTION("unsupported planar joint") {
    expect_model_error(robot(mk_link("a") + mk_link("b") + joint("slider2d", "planar", "a", "b")),
                       {"joint 'slider2d'", "planar"});
  }
  SECTION("floating joint inside the tree") {
    expect_model_error(robot(mk_link("a") + mk_link("b") + joint("float", "floating", "a", "b")),
                       {"joint 'float'", "floating"});
  }
  SECTION("two roots") {
    expect_model_error(robot(mk_link("a") + mk_link("b")), {"does not parse", "root"});
  }
  SECTION("cycle with no root") {
    expect_model_error(robot(mk_link("a") + mk_link("b") + joint("j1", "revolute", "a", "b") +
                             joint("j2", "revolute", "b", "a")),
                       {"joint 'j", "cycle", "a -> b -> a"});
  }
  SECTION("cycle disconnected from the root") {
    expect_model_error(robot(mk_link("r") + mk_link("a") + mk_link("b") + mk_link("c") +
                             joint("j0", "revolute", "r", "a") + joint("j1", "revolute", "b", "c") +
                             joint("j2", "revolute", "c", "b")),
                       {"joint 'j", "cycle", "b -> c -> b"});
  }
  SECTION("link with two parents") {
    expect_model_error(
        robot(mk_link("r") + mk_link("a") + mk_link("b") + joint("j0", "revolute", "r", "a") +
              joint("j1", "revolute", "r", "b") + joint("j2", "revolute", "a", "b")),
        {"link 'b'", "more than one joint"});
  }
  SECTION("unknown link in a joint") {
    expect_model_error(robot(mk_link("a") + joint("j", "revolute", "a", "ghost")),
                       {"does not parse", "ghost"});
  }
  SECTION("non-finite mass") {
    // urdfdom only logs this one (and returns a model); the loader turns its message into the
    // error.
    expect_model_error(robot(mk_link("a", "nan")), {"does not parse", "mass [nan]", "Link [a]"});
  }
  SECTION("negative mass") {
    expect_model_error(robot(mk_link("a", "-1")), {"link 'a'", "negative mass"});
  }
  SECTION("zero axis") {
    std::string j = joint("j", "revolute", "a", "b");
    j = rbd_test::replace_all(j, "0 0 1", "0 0 0");
    expect_model_error(robot(mk_link("a") + mk_link("b") + j), {"joint 'j'", "zero axis"});
  }
  SECTION("non-finite values through the building API") {
    Model m;
    const Eigen::Vector3d nan_axis(std::nan(""), 0, 1);
    CHECK_THROWS_AS(m.add_joint(0, JointType::Revolute, nan_axis, SE3<double>(), "j"), ModelError);
    SE3<double> bad;
    bad.p[0] = std::numeric_limits<double>::infinity();
    CHECK_THROWS_AS(m.add_joint(0, JointType::Revolute, Eigen::Vector3d::UnitZ(), bad, "j"),
                    ModelError);
    Inertia<double> Y;
    Y.m = std::nan("");
    CHECK_THROWS_AS(m.append_body(0, Y), ModelError);
    const JointIndex j =
        m.add_joint(0, JointType::Revolute, Eigen::Vector3d::UnitZ(), SE3<double>(), "j");
    CHECK_THROWS_WITH(
        m.add_joint(j, JointType::Prismatic, Eigen::Vector3d::UnitZ(), SE3<double>(), "j"),
        Contains("already exists"));
  }
  SECTION("missing file") {
    CHECK_THROWS_WITH(build_model_from_urdf_file("/nonexistent/x.urdf"),
                      Contains("/nonexistent/x.urdf") && Contains("cannot open"));
    CHECK_THROWS_AS(build_model_from_urdf_file("/nonexistent/x.urdf"), ModelError);
    CHECK_THROWS_WITH(build_model_from_urdf_file("/"), Contains("/") && Contains("is a directory"));
  }
}

TEST_CASE("a floating joint below a fixed root becomes the free-flyer", "[rbd][urdf]") {
  UrdfOptions o;
  o.root = RootJoint::Fixed;
  const Model m =
      build_model_from_urdf_string(robot(mk_link("world", "0") + mk_link("body") + mk_link("arm") +
                                         joint("reference", "floating", "world", "body") +
                                         joint("hinge", "revolute", "body", "arm")),
                                   o);
  CHECK(m.nq() == 8);
  CHECK(m.nv() == 7);
  CHECK(m.joint(1).type == JointType::FreeFlyer);
  CHECK(m.joint(1).name == "reference");
  // The same file with a free-flyer root refuses the floating joint.
  expect_model_error(robot(mk_link("world", "0") + mk_link("body") +
                           joint("reference", "floating", "world", "body")),
                     {"joint 'reference'", "floating"});
}

TEST_CASE("bad arguments throw InputError", "[rbd][errors]") {
  const Model m = build_model_from_urdf_file(rbd_test::rope_biped_path());
  Data<double> d(m);
  const Eigen::VectorXd q = neutral(m), v = Eigen::VectorXd::Zero(m.nv());
  CHECK_THROWS_AS(m.frame_id("no_such_frame"), InputError);
  CHECK_THROWS_WITH(m.frame_id("no_such_frame"),
                    Contains("no_such_frame") && Contains("left_foot"));
  CHECK_THROWS_AS(m.joint_id("no_such_joint"), InputError);
  CHECK_THROWS_AS(m.frame_id("left_foot", FrameType::Joint), InputError);
  const Eigen::VectorXd short_q = Eigen::VectorXd::Zero(m.nq() - 1);
  CHECK_THROWS_WITH(rnea(m, d, short_q, v, v),
                    Contains("rnea") && Contains("q has size 16") && Contains("17"));
  CHECK_THROWS_AS(crba(m, d, v), InputError);
  CHECK_THROWS_AS(forward_kinematics(m, d, q, q), InputError);
  CHECK_THROWS_AS(integrate<double>(m, q, q), InputError);
  Eigen::VectorXd bad = q;
  bad[2] = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(rnea(m, d, bad, v, v), Contains("non-finite"));
  Eigen::VectorXd badv = v;
  badv[0] = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(nonlinear_effects(m, d, q, badv), InputError);
  CHECK_THROWS_AS(get_frame_jacobian(m, d, m.nframes(), ReferenceFrame::Local), InputError);
  // Every rbd error is a std::runtime_error.
  CHECK_THROWS_AS(m.frame_id("x"), std::runtime_error);
}
