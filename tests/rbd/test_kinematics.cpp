// Kinematics: joint order, frames, Jacobians against finite differences,
// frame velocities and classical accelerations, centre of mass.
#include <catch2/catch.hpp>

#include "test_models.hpp"

using namespace belay::rbd;
using rbd_test::max_abs;

namespace {

const ReferenceFrame kAllRf[] = {ReferenceFrame::Local, ReferenceFrame::LocalWorldAligned,
                                 ReferenceFrame::World};

SE3<double> placement_at(const Model& m, Data<double>& d, const Eigen::VectorXd& q, FrameIndex f) {
  forward_kinematics(m, d, q);
  return frame_placement(m, d, f);
}

// Jacobian of frame f by central differences of its placement along integrate(q, +-eps e_k).
Matrix6X<double> fd_jacobian(const Model& m, Data<double>& d, const Eigen::VectorXd& q,
                             FrameIndex f, ReferenceFrame rf) {
  const double eps = 1e-6;
  const SE3<double> M0 = placement_at(m, d, q, f);
  Matrix6X<double> J(6, m.nv());
  for (int k = 0; k < m.nv(); ++k) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(m.nv());
    e[k] = eps;
    const SE3<double> Mp = placement_at(m, d, integrate<double>(m, q, e), f);
    const SE3<double> Mm = placement_at(m, d, integrate<double>(m, q, (-e).eval()), f);
    const Eigen::Vector3d dp = (Mp.p - Mm.p) / (2 * eps);  // world
    const Eigen::Vector3d w_local =
        (rbd_test::log3(M0.R.transpose() * Mp.R) - rbd_test::log3(M0.R.transpose() * Mm.R)) /
        (2 * eps);  // local
    const Eigen::Vector3d w_world = M0.R * w_local;
    switch (rf) {
      case ReferenceFrame::Local:
        J.col(k) << M0.R.transpose() * dp, w_local;
        break;
      case ReferenceFrame::LocalWorldAligned:
        J.col(k) << dp, w_world;
        break;
      case ReferenceFrame::World:
        J.col(k) << dp - w_world.cross(M0.p), w_world;
        break;
    }
  }
  return J;
}

}  // namespace

TEST_CASE("joint order is depth-first with siblings ordered by joint name", "[rbd][kinematics]") {
  const Model m = rbd_test::tree_model();
  const std::vector<std::string> expected{"root_joint", "a_leg", "knee", "z_arm", "elbow", "slide"};
  CHECK(m.joint_names() == expected);
  CHECK(m.nq() == 7 + 1 + 1 + 1 + 2 + 1);
  CHECK(m.nv() == 6 + 1 + 1 + 1 + 1 + 1);
  CHECK(m.joint(m.joint_id("knee")).parent == m.joint_id("a_leg"));
  CHECK(m.joint(m.joint_id("slide")).parent == m.joint_id("elbow"));
  CHECK(m.joint(m.joint_id("a_leg")).axis_kind == AxisKind::Unaligned);  // (0, 0, -1), as Pinocchio
  CHECK(m.joint(m.joint_id("knee")).axis_kind == AxisKind::X);
  CHECK(m.joint(m.joint_id("z_arm")).axis.norm() == Approx(1.0).epsilon(1e-15));
  // Frame order as Pinocchio's parser.
  const std::vector<std::pair<std::string, FrameType>> frames{
      {"universe", FrameType::FixedJoint}, {"root_joint", FrameType::Joint},
      {"torso", FrameType::Body},          {"a_leg", FrameType::Joint},
      {"leg1", FrameType::Body},           {"knee", FrameType::Joint},
      {"shin", FrameType::Body},           {"m_sensor_fixed", FrameType::FixedJoint},
      {"sensor", FrameType::Body},         {"z_arm", FrameType::Joint},
      {"arm1", FrameType::Body},           {"elbow", FrameType::Joint},
      {"arm2", FrameType::Body},           {"tool_fixed", FrameType::FixedJoint},
      {"tool", FrameType::Body},           {"slide", FrameType::Joint},
      {"finger", FrameType::Body}};
  REQUIRE(m.nframes() == frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) {
    CHECK(m.frame(k).name == frames[k].first);
    CHECK(m.frame(k).type == frames[k].second);
  }
  CHECK(m.frame(m.frame_id("sensor")).parent_joint == 1);
  CHECK(m.frame(m.frame_id("tool")).parent_joint == m.joint_id("elbow"));
  // Total mass includes the welded links.
  CHECK(m.total_mass() == Approx(5.0 + 1.5 + 1.0 + 0.3 + 0.2 + 2.0 + 1.2 + 0.4).epsilon(1e-14));
  // Fixed-base variant: no free-flyer, root link welded to the universe.
  const Model fb = rbd_test::tree_model(RootJoint::Fixed);
  CHECK(fb.nq() == m.nq() - 7);
  CHECK(fb.joint_names().front() == "a_leg");
  CHECK(fb.frame(fb.frame_id("torso")).parent_joint == 0);
  CHECK(fb.total_mass() == Approx(m.total_mass() - 5.0 - 0.4).epsilon(1e-14));
}

TEST_CASE("forward kinematics at the neutral posture composes the URDF origins",
          "[rbd][kinematics]") {
  const Model m = rbd_test::tree_model();
  Data<double> d(m);
  forward_kinematics(m, d, neutral(m));
  update_frame_placements(m, d);
  auto rpy = [](double r, double p, double y) {
    return (Eigen::AngleAxisd(y, Eigen::Vector3d::UnitZ()) *
            Eigen::AngleAxisd(p, Eigen::Vector3d::UnitY()) *
            Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()))
        .toRotationMatrix();
  };
  const SE3<double> z_arm(rpy(0.3, -0.2, 0.5), Eigen::Vector3d(0.1, 0.2, 0.3));
  const SE3<double> elbow(rpy(0, 0.4, 0), Eigen::Vector3d(0.0, 0.05, 0.25));
  const SE3<double> tool(rpy(0.2, 0.1, -0.3), Eigen::Vector3d(0.02, 0.0, 0.24));
  const SE3<double> slide(rpy(0, -0.3, 0), Eigen::Vector3d(0, 0, 0.05));
  const SE3<double> want = z_arm * elbow * tool * slide;
  const SE3<double>& got = d.oMf[m.frame_id("finger")];
  CHECK(got.p.isApprox(want.p, 1e-14));
  CHECK(got.R.isApprox(want.R, 1e-14));
  // A rotated joint: z_arm by 0.7 rad about its (normalised) axis.
  Eigen::VectorXd q = neutral(m);
  q[m.joint(m.joint_id("z_arm")).idx_q] = 0.7;
  forward_kinematics(m, d, q);
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  const SE3<double> rot(Eigen::AngleAxisd(0.7, axis).toRotationMatrix(), Eigen::Vector3d::Zero());
  const SE3<double> want2 = z_arm * rot * elbow * tool * slide;
  const SE3<double> got2 = frame_placement(m, d, m.frame_id("finger"));
  CHECK(got2.p.isApprox(want2.p, 1e-14));
  CHECK(got2.R.isApprox(want2.R, 1e-14));
}

TEST_CASE("frame Jacobians match finite differences (LOCAL, LOCAL_WORLD_ALIGNED, WORLD)",
          "[rbd][kinematics]") {
  std::mt19937 rng(17);
  std::vector<Model> models;
  models.push_back(rbd_test::tree_model());
  models.push_back(rbd_test::tree_model(RootJoint::Fixed));
  models.push_back(build_model_from_urdf_file(rbd_test::rope_biped_path()));
  for (const Model& m : models) {
    Data<double> d(m);
    const Eigen::VectorXd q = rbd_test::random_q(m, rng);
    compute_joint_jacobians(m, d, q);
    for (FrameIndex f = 0; f < m.nframes(); ++f) {
      for (ReferenceFrame rf : kAllRf) {
        INFO(m.name() << " frame " << m.frame(f).name << " " << to_string(rf));
        const Matrix6X<double> J = get_frame_jacobian(m, d, f, rf);
        Data<double> d2(m);
        const Matrix6X<double> J2 = compute_frame_jacobian(m, d2, q, f, rf);
        CHECK(max_abs(J - J2) < 1e-13);
        CHECK(max_abs(J - fd_jacobian(m, d2, q, f, rf)) < 1e-7);
      }
    }
  }
}

TEST_CASE("frame velocities = J v; classical accelerations match finite differences",
          "[rbd][kinematics]") {
  std::mt19937 rng(23);
  for (const Model& m :
       {rbd_test::tree_model(), build_model_from_urdf_file(rbd_test::rope_biped_path())}) {
    Data<double> d(m);
    const Eigen::VectorXd q = rbd_test::random_q(m, rng);
    const Eigen::VectorXd v = rbd_test::random_v(m, rng);
    const Eigen::VectorXd a = rbd_test::random_v(m, rng);
    compute_joint_jacobians(m, d, q);
    forward_kinematics(m, d, q, v, a);
    const double h = 1e-4;
    for (FrameIndex f = 0; f < m.nframes(); ++f) {
      INFO(m.name() << " frame " << m.frame(f).name);
      for (ReferenceFrame rf : kAllRf) {
        const Matrix6X<double> J = get_frame_jacobian(m, d, f, rf);
        CHECK(max_abs(get_frame_velocity(m, d, f, rf) - J * v) < 1e-12);
      }
      // q(t) = integrate(q, t v + t^2/2 a) is second-order exact for v' = a.
      const Motion<double> acc =
          get_frame_classical_acceleration(m, d, f, ReferenceFrame::LocalWorldAligned);
      const Motion<double> acc_local =
          get_frame_classical_acceleration(m, d, f, ReferenceFrame::Local);
      Data<double> d2(m);
      const Eigen::Vector3d pp =
          placement_at(m, d2, integrate<double>(m, q, (h * v + 0.5 * h * h * a).eval()), f).p;
      const Eigen::Vector3d pm =
          placement_at(m, d2, integrate<double>(m, q, (-h * v + 0.5 * h * h * a).eval()), f).p;
      const SE3<double> M0 = placement_at(m, d2, q, f);
      const Eigen::Vector3d p_ddot = (pp - 2 * M0.p + pm) / (h * h);
      CHECK(max_abs(lin(acc) - p_ddot) < 1e-5 * (1 + p_ddot.norm()));
      CHECK(max_abs(M0.R.transpose() * lin(acc) - lin(acc_local)) < 1e-12);
      // Angular accelerations: same vector in two bases.
      CHECK(max_abs(M0.R * ang(acc_local) - ang(acc)) < 1e-12);
    }
  }
}

TEST_CASE("centre of mass and its Jacobian", "[rbd][kinematics]") {
  std::mt19937 rng(29);
  for (const Model& m : {rbd_test::tree_model(), rbd_test::tree_model(RootJoint::Fixed),
                         build_model_from_urdf_file(rbd_test::rope_biped_path())}) {
    INFO(m.name());
    Data<double> d(m);
    const Eigen::VectorXd q = rbd_test::random_q(m, rng);
    // Mass-weighted mean of the bodies' CoMs, computed link by link from frames.
    const Eigen::Vector3d c = center_of_mass(m, d, q);
    CHECK(d.mass == Approx(m.total_mass()).epsilon(1e-14));
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t i = 1; i < m.njoints(); ++i)
      sum += d.oMi[i].R * m.joint(i).inertia.h + m.joint(i).inertia.m * d.oMi[i].p;
    CHECK(c.isApprox(sum / m.total_mass(), 1e-14));
    const Eigen::MatrixXd Jc = jacobian_center_of_mass(m, d, q);
    CHECK(d.com.isApprox(c, 1e-14));
    const double eps = 1e-6;
    for (int k = 0; k < m.nv(); ++k) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(m.nv());
      e[k] = eps;
      Data<double> d2(m);
      const Eigen::Vector3d cp = center_of_mass(m, d2, integrate<double>(m, q, e));
      const Eigen::Vector3d cm = center_of_mass(m, d2, integrate<double>(m, q, (-e).eval()));
      CHECK(max_abs((cp - cm) / (2 * eps) - Jc.col(k)) < 1e-8);
    }
  }
}
