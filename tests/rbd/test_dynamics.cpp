// Dynamics: CRBA, RNEA, nonlinear effects, gravity, energy; closed forms.
#include <catch2/catch.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <sstream>

#include "test_models.hpp"

using namespace belay::rbd;
using rbd_test::max_abs;

namespace {

std::vector<Model> generic_models() {
  std::vector<Model> ms;
  ms.push_back(rbd_test::tree_model(RootJoint::FreeFlyer));
  ms.push_back(rbd_test::tree_model(RootJoint::Fixed));
  ms.push_back(build_model_from_urdf_file(rbd_test::rope_biped_path()));
  return ms;
}

// Forward dynamics through M^{-1}(tau - h).
Eigen::VectorXd fd(const Model& m, Data<double>& d, const Eigen::VectorXd& q,
                   const Eigen::VectorXd& v, const Eigen::VectorXd& tau) {
  const Eigen::MatrixXd M = crba(m, d, q);
  const Eigen::VectorXd h = nonlinear_effects(m, d, q, v);
  return M.llt().solve(tau - h);
}

double energy(const Model& m, Data<double>& d, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  return kinetic_energy(m, d, q, v) + potential_energy(m, d, q);
}

}  // namespace

TEST_CASE("crba: symmetric positive definite, 1/2 v'Mv = kinetic energy", "[rbd][dynamics]") {
  std::mt19937 rng(7);
  for (const Model& m : generic_models()) {
    INFO(m.name());
    Data<double> d(m);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd q = rbd_test::random_q(m, rng);
      const Eigen::VectorXd v = rbd_test::random_v(m, rng);
      const Eigen::MatrixXd M = crba(m, d, q);
      CHECK(max_abs(M - M.transpose()) == 0.0);
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
      CHECK(es.eigenvalues().minCoeff() > 0);
      CHECK(0.5 * v.dot(M * v) == Approx(kinetic_energy(m, d, q, v)).epsilon(1e-12));
    }
  }
}

TEST_CASE("rnea(q, v, a) = M(q) a + h(q, v); h(q, 0) = g(q)", "[rbd][dynamics]") {
  std::mt19937 rng(11);
  for (const Model& m : generic_models()) {
    INFO(m.name());
    Data<double> d(m);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd q = rbd_test::random_q(m, rng);
      const Eigen::VectorXd v = rbd_test::random_v(m, rng, 2.0);
      const Eigen::VectorXd a = rbd_test::random_v(m, rng, 3.0);
      const Eigen::VectorXd tau = rnea(m, d, q, v, a);
      const Eigen::MatrixXd M = crba(m, d, q);
      const Eigen::VectorXd h = nonlinear_effects(m, d, q, v);
      const Eigen::VectorXd g = generalized_gravity(m, d, q);
      const double scale = 1.0 + tau.cwiseAbs().maxCoeff();
      CHECK(max_abs(tau - (M * a + h)) < 1e-12 * scale);
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m.nv());
      CHECK(max_abs(nonlinear_effects(m, d, q, zero) - g) < 1e-12 * scale);
      CHECK(max_abs(rnea(m, d, q, zero, zero) - g) < 1e-12 * scale);
    }
  }
}

TEST_CASE("generalized gravity is the gradient of the potential energy", "[rbd][dynamics]") {
  std::mt19937 rng(5);
  for (const Model& m : generic_models()) {
    INFO(m.name());
    Data<double> d(m);
    const Eigen::VectorXd q = rbd_test::random_q(m, rng);
    const Eigen::VectorXd g = generalized_gravity(m, d, q);
    const double eps = 1e-6;
    for (int k = 0; k < m.nv(); ++k) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(m.nv());
      e[k] = eps;
      const double up = potential_energy(m, d, integrate<double>(m, q, e));
      const double um = potential_energy(m, d, integrate<double>(m, q, (-e).eval()));
      CHECK((up - um) / (2 * eps) == Approx(g[k]).margin(1e-6));
    }
  }
}

TEST_CASE("energy is conserved along a free motion (RK4, tau = 0)", "[rbd][dynamics]") {
  for (RootJoint root : {RootJoint::Fixed, RootJoint::FreeFlyer}) {
    const Model m = rbd_test::tree_model(root);
    INFO("root " << (root == RootJoint::Fixed ? "fixed" : "free-flyer"));
    Data<double> d(m);
    std::mt19937 rng(3);
    Eigen::VectorXd q = rbd_test::random_q(m, rng);
    Eigen::VectorXd v = rbd_test::random_v(m, rng, 1.0);
    const Eigen::VectorXd tau = Eigen::VectorXd::Zero(m.nv());
    const double e0 = energy(m, d, q, v);
    const double dt = 1e-3;
    double scale = std::abs(e0) + kinetic_energy(m, d, q, v) + 1.0;
    for (int step = 0; step < 400; ++step) {
      // RK4 with the stages' configuration increments taken from q (integrate), velocities in R^n.
      const Eigen::VectorXd k1v = v, k1a = fd(m, d, q, v, tau);
      const Eigen::VectorXd q2 = integrate<double>(m, q, (0.5 * dt * k1v).eval()),
                            v2 = v + 0.5 * dt * k1a;
      const Eigen::VectorXd k2v = v2, k2a = fd(m, d, q2, v2, tau);
      const Eigen::VectorXd q3 = integrate<double>(m, q, (0.5 * dt * k2v).eval()),
                            v3 = v + 0.5 * dt * k2a;
      const Eigen::VectorXd k3v = v3, k3a = fd(m, d, q3, v3, tau);
      const Eigen::VectorXd q4 = integrate<double>(m, q, (dt * k3v).eval()), v4 = v + dt * k3a;
      const Eigen::VectorXd k4v = v4, k4a = fd(m, d, q4, v4, tau);
      q = integrate<double>(m, q, (dt / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)).eval());
      v = v + dt / 6 * (k1a + 2 * k2a + 2 * k3a + k4a);
    }
    const double e1 = energy(m, d, q, v);
    INFO("E0 " << e0 << " E1 " << e1);
    CHECK(std::abs(e1 - e0) < 1e-6 * scale);
    // Something actually moved.
    CHECK(kinetic_energy(m, d, q, v) > 0);
  }
}

TEST_CASE("closed form: single pendulum", "[rbd][dynamics]") {
  const double mass = 2.5, l = 0.7, Iyy = 0.03;
  const std::string urdf = R"(<robot name="pendulum">
    <link name="base"/>
    <joint name="hinge" type="revolute">
      <parent link="base"/><child link="bob"/>
      <origin xyz="0 0 1" rpy="0 0 0"/><axis xyz="0 1 0"/>
      <limit lower="-10" upper="10" effort="1" velocity="1"/>
    </joint>
    <link name="bob">
      <inertial><origin xyz="0 0 -0.7"/><mass value="2.5"/>
        <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/></inertial>
    </link>
  </robot>)";
  UrdfOptions o;
  o.root = RootJoint::Fixed;
  const Model m = build_model_from_urdf_string(urdf, o);
  REQUIRE(m.nq() == 1);
  REQUIRE(m.nv() == 1);
  Data<double> d(m);
  for (double th : {-1.2, 0.0, 0.4, 2.0}) {
    Eigen::VectorXd q(1), v(1), a(1);
    q << th;
    v << 0.8;
    a << -0.3;
    const double Mth = Iyy + mass * l * l;
    CHECK(crba(m, d, q)(0, 0) == Approx(Mth).epsilon(1e-14));
    // Bob at R_y(th) (0, 0, -l): height -l cos(th); U = -m g l cos(th), g(th) = m g l sin(th).
    CHECK(rnea(m, d, q, v, a)[0] ==
          Approx(Mth * a[0] + mass * 9.81 * l * std::sin(th)).epsilon(1e-13));
    CHECK(nonlinear_effects(m, d, q, v)[0] == Approx(mass * 9.81 * l * std::sin(th)).margin(1e-12));
    center_of_mass(m, d, q);
    CHECK(d.com.isApprox(Eigen::Vector3d(-l * std::sin(th), 0, 1 - l * std::cos(th)), 1e-14));
    CHECK(kinetic_energy(m, d, q, v) == Approx(0.5 * Mth * v[0] * v[0]).epsilon(1e-14));
  }
}

TEST_CASE("closed form: free-flying rigid body", "[rbd][dynamics]") {
  const std::string urdf = R"(<robot name="brick">
    <link name="brick">
      <inertial><origin xyz="@C@" rpy="0 0 0"/><mass value="3.0"/>
        <inertia ixx="0.4" ixy="0.02" ixz="-0.01" iyy="0.3" iyz="0.03" izz="0.2"/></inertial>
    </link>
  </robot>)";
  const double mass = 3.0;
  Eigen::Matrix3d Ic;
  Ic << 0.4, 0.02, -0.01, 0.02, 0.3, 0.03, -0.01, 0.03, 0.2;
  std::mt19937 rng(2);
  for (const char* c_str : {"0 0 0", "0.1 -0.2 0.05"}) {
    const Model m = build_model_from_urdf_string(rbd_test::replace_all(urdf, "@C@", c_str));
    REQUIRE(m.nq() == 7);
    REQUIRE(m.nv() == 6);
    Data<double> d(m);
    std::istringstream is(c_str);
    Eigen::Vector3d c;
    is >> c[0] >> c[1] >> c[2];
    const Eigen::Matrix3d C = skew<double>(c);
    Eigen::MatrixXd Mw(6, 6);
    Mw << mass * Eigen::Matrix3d::Identity(), -mass * C, mass * C, Ic - mass * C * C;
    const Eigen::VectorXd q = rbd_test::random_q(m, rng);
    const Eigen::VectorXd v = rbd_test::random_v(m, rng);
    const Eigen::MatrixXd M = crba(m, d, q);
    CHECK(max_abs(M - Mw) < 1e-14);
    if (c.isZero()) {
      CHECK(max_abs(M.topRightCorner(3, 3)) == 0.0);
      CHECK(max_abs(M.bottomRightCorner(3, 3) - Ic) < 1e-15);
    }
    // Gravity in the body frame: g(q) = -[m R^T g0; m c x R^T g0].
    const Eigen::Matrix3d R = Eigen::Quaterniond(q[6], q[3], q[4], q[5]).toRotationMatrix();
    const Eigen::Vector3d gb = R.transpose() * Eigen::Vector3d(0, 0, -9.81);
    Eigen::VectorXd gw(6);
    gw << -mass * gb, -mass * c.cross(gb);
    CHECK(max_abs(generalized_gravity(m, d, q) - gw) < 1e-12);
    // Newton-Euler in the body frame: h = v x* (M v) + g.
    const Eigen::VectorXd Mv = Mw * v;
    const Eigen::Vector3d vl = v.head<3>(), w = v.tail<3>();
    Eigen::VectorXd hw(6);
    hw << w.cross(Mv.head<3>()), w.cross(Mv.tail<3>()) + vl.cross(Mv.head<3>());
    CHECK(max_abs(nonlinear_effects(m, d, q, v) - (hw + gw)) < 1e-12);
  }
}

TEST_CASE("fixed joints are merged exactly (a locked prismatic joint gives the same dynamics)",
          "[rbd][dynamics]") {
  const Model fixed = rbd_test::tree_model(RootJoint::FreeFlyer, "continuous", "fixed");
  const Model moving = rbd_test::tree_model(RootJoint::FreeFlyer, "continuous", "prismatic");
  REQUIRE(moving.nv() == fixed.nv() + 1);
  Data<double> df(fixed), dm(moving);
  // Map each velocity coordinate of `fixed` to `moving` by name.
  const auto fn = fixed.v_names(), mn = moving.v_names();
  std::vector<int> map;
  for (const auto& n : fn) map.push_back(int(std::find(mn.begin(), mn.end(), n) - mn.begin()));
  const int extra_v = moving.joint(moving.joint_id("tool_fixed")).idx_v;
  const int extra_q = moving.joint(moving.joint_id("tool_fixed")).idx_q;
  std::mt19937 rng(9);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd qf = rbd_test::random_q(fixed, rng), vf = rbd_test::random_v(fixed, rng),
                          af = rbd_test::random_v(fixed, rng);
    Eigen::VectorXd qm(moving.nq()), vm = Eigen::VectorXd::Zero(moving.nv()), am = vm;
    qm << qf.head(extra_q), 0.0, qf.tail(fixed.nq() - extra_q);
    for (int k = 0; k < fixed.nv(); ++k) {
      vm[map[k]] = vf[k];
      am[map[k]] = af[k];
    }
    REQUIRE(vm[extra_v] == 0.0);
    const Eigen::MatrixXd Mf = crba(fixed, df, qf), Mm = crba(moving, dm, qm);
    const Eigen::VectorXd tf = rnea(fixed, df, qf, vf, af), tm = rnea(moving, dm, qm, vm, am);
    for (int r = 0; r < fixed.nv(); ++r) {
      CHECK(tf[r] == Approx(tm[map[r]]).margin(1e-12));
      for (int c = 0; c < fixed.nv(); ++c)
        CHECK(Mf(r, c) == Approx(Mm(map[r], map[c])).margin(1e-13));
    }
    // Frames after the fixed joint are at the same place.
    forward_kinematics(fixed, df, qf);
    forward_kinematics(moving, dm, qm);
    for (const char* f : {"tool", "finger", "tool_fixed", "sensor"}) {
      const SE3<double> a = frame_placement(fixed, df, fixed.frame_id(f));
      const SE3<double> b = frame_placement(moving, dm, moving.frame_id(f));
      CHECK(a.p.isApprox(b.p, 1e-13));
      CHECK(a.R.isApprox(b.R, 1e-13));
    }
  }
}

TEST_CASE("continuous joints (cos, sin) match revolute joints", "[rbd][dynamics]") {
  const Model cont = rbd_test::tree_model(RootJoint::FreeFlyer, "continuous");
  const Model rev = rbd_test::tree_model(RootJoint::FreeFlyer, "revolute");
  REQUIRE(cont.nq() == rev.nq() + 1);
  REQUIRE(cont.nv() == rev.nv());
  const Joint& je = cont.joint(cont.joint_id("elbow"));
  CHECK(je.type == JointType::RevoluteUnbounded);
  CHECK(je.nq == 2);
  Data<double> dc(cont), dr(rev);
  std::mt19937 rng(4);
  const Eigen::VectorXd qr = rbd_test::random_q(rev, rng), v = rbd_test::random_v(rev, rng),
                        a = rbd_test::random_v(rev, rng);
  const int iq = rev.joint(rev.joint_id("elbow")).idx_q;
  Eigen::VectorXd qc(cont.nq());
  qc << qr.head(iq), std::cos(qr[iq]), std::sin(qr[iq]), qr.tail(rev.nq() - iq - 1);
  CHECK(max_abs(crba(cont, dc, qc) - crba(rev, dr, qr)) < 1e-13);
  CHECK(max_abs(rnea(cont, dc, qc, v, a) - rnea(rev, dr, qr, v, a)) < 1e-12);
}
