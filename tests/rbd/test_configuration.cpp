// Configuration space: neutral, integrate, difference, random, normalize.
#include <catch2/catch.hpp>

#include "test_models.hpp"

using namespace belay::rbd;
using rbd_test::max_abs;

TEST_CASE("neutral configuration", "[rbd][configuration]") {
  const Model m = rbd_test::tree_model();
  const Eigen::VectorXd q = neutral(m);
  REQUIRE(q.size() == m.nq());
  CHECK(q.head<7>() == (Eigen::VectorXd(7) << 0, 0, 0, 0, 0, 0, 1).finished());
  const int ie = m.joint(m.joint_id("elbow")).idx_q;
  CHECK(q[ie] == 1.0);
  CHECK(q[ie + 1] == 0.0);
  CHECK(max_abs(integrate<double>(m, q, Eigen::VectorXd::Zero(m.nv()).eval()) - q) == 0.0);
}

TEST_CASE("integrate: free-flyer exp6 in the local frame", "[rbd][configuration]") {
  const Model m = build_model_from_urdf_string(R"(<robot name="b"><link name="b"/></robot>)");
  REQUIRE(m.nq() == 7);
  // Pure translation in the local frame of a rotated base.
  Eigen::VectorXd q(7);
  const Eigen::Quaterniond r(Eigen::AngleAxisd(0.5, Eigen::Vector3d(1, 2, 3).normalized()));
  q << 0.1, 0.2, 0.3, r.x(), r.y(), r.z(), r.w();
  Eigen::VectorXd v(6);
  v << 1, -2, 0.5, 0, 0, 0;
  Eigen::VectorXd q1 = integrate<double>(m, q, v);
  CHECK(q1.head<3>().isApprox(q.head<3>() + r.toRotationMatrix() * v.head<3>(), 1e-15));
  CHECK(q1.tail<4>().isApprox(q.tail<4>(), 1e-15));
  // Pure rotation: q * exp(w).
  v << 0, 0, 0, 0.3, -0.2, 0.9;
  q1 = integrate<double>(m, q, v);
  const Eigen::Quaterniond dq(Eigen::AngleAxisd(v.tail<3>().norm(), v.tail<3>().normalized()));
  const Eigen::Quaterniond want = r * dq;
  CHECK(q1.tail<4>().isApprox(want.coeffs(), 1e-15));
  CHECK(q1.head<3>().isApprox(q.head<3>(), 1e-15));
  // Screw motion: constant body twist for unit time = exp6 (check with a fine Euler-on-group
  // integration).
  v << 0.4, 0.1, -0.3, 0.7, -0.5, 0.2;
  q1 = integrate<double>(m, q, v);
  Eigen::VectorXd qs = q;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    // Small steps: exact rotation, midpoint rule for the position.
    const Eigen::Quaterniond rq(qs[6], qs[3], qs[4], qs[5]);
    const Eigen::Vector3d w = v.tail<3>() / n;
    const Eigen::Quaterniond half(Eigen::AngleAxisd(0.5 * w.norm(), w.normalized()));
    qs.head<3>() += (rq * half).toRotationMatrix() * v.head<3>() / n;  // midpoint rule
    const Eigen::Quaterniond step(Eigen::AngleAxisd(w.norm(), w.normalized()));
    const Eigen::Quaterniond nq = rq * step;
    qs.tail<4>() = nq.coeffs();
  }
  CHECK(max_abs(qs - q1) < 1e-6);
  // Tiny rotations use the Taylor branch and stay accurate.
  v << 1e-9, 0, 0, 1e-9, -2e-9, 0;
  q1 = integrate<double>(m, q, v);
  CHECK(difference<double>(m, q, q1).isApprox(v, 1e-6));
}

TEST_CASE("difference inverts integrate", "[rbd][configuration]") {
  std::mt19937 rng(31);
  for (const Model& m :
       {rbd_test::tree_model(), build_model_from_urdf_file(rbd_test::rope_biped_path())}) {
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q0 = rbd_test::random_q(m, rng);
      const Eigen::VectorXd v = rbd_test::random_v(m, rng, 1.0);  // |w| < pi
      const Eigen::VectorXd q1 = integrate<double>(m, q0, v);
      CHECK(max_abs(difference<double>(m, q0, q1) - v) < 1e-12);
      const Eigen::VectorXd q2 = rbd_test::random_q(m, rng);
      // Equal as configurations (a quaternion and its negative are the same rotation).
      const Eigen::VectorXd q3 = integrate<double>(m, q0, difference<double>(m, q0, q2));
      CHECK(max_abs(difference<double>(m, q2, q3)) < 1e-12);
      CHECK(q3.segment<4>(3).dot(q0.segment<4>(3)) >= 0);  // Pinocchio's sign rule
      CHECK(max_abs(difference<double>(m, q0, q0)) < 1e-15);
    }
  }
}

TEST_CASE("random configurations respect the limits; normalize", "[rbd][configuration]") {
  const Model m = build_model_from_urdf_file(rbd_test::rope_biped_path());
  std::mt19937 rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = random_configuration(m, rng);
    CHECK(q.segment<4>(3).norm() == Approx(1.0).epsilon(1e-14));
    for (int k = 7; k < m.nq(); ++k) {
      CHECK(q[k] >= m.lower_position_limit()[k]);
      CHECK(q[k] <= m.upper_position_limit()[k]);
    }
  }
  Eigen::VectorXd q = neutral(m);
  q.segment<4>(3) << 0, 0, 0, 2;
  CHECK(normalize(m, q).segment<4>(3) == Eigen::Vector4d(0, 0, 0, 1));
}
