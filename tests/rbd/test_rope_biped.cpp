// The rope-biped template model against the reference values of docs/rope_biped.md §3.6
// (computed with Pinocchio 3.7), at the two nominal postures.
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <fstream>
#include <sstream>

#include "test_models.hpp"

using namespace belay::rbd;
using Catch::Matchers::WithinAbs;

namespace {

Eigen::VectorXd nominal(double alpha, double qr) {
  Eigen::VectorXd q(17);
  q << 0, 0, 0, 0, 0, 0, 1, 0.15, 0, 0.5, 0.15, 0, 0.5, 0, alpha, 0, qr;
  return q;
}

void check_vec(const Eigen::Vector3d& got, const Eigen::Vector3d& want, double tol) {
  INFO("got " << got.transpose() << ", want " << want.transpose());
  for (int k = 0; k < 3; ++k) CHECK_THAT(got[k], WithinAbs(want[k], tol));
}

struct Posture {
  double alpha, qr;
  Eigen::Vector3d anchor, com;
  double base_my, ball_y, rope;
};

}  // namespace

TEST_CASE("rope biped: sizes, joint order, masses, frames", "[rbd][rope_biped]") {
  const Model m = build_model_from_urdf_file(rbd_test::rope_biped_path());
  CHECK(m.nq() == 17);
  CHECK(m.nv() == 16);
  const std::vector<std::string> expected{
      "root_joint",  "left_leg_x",  "left_leg_y",  "left_leg_z",  "right_leg_x",   "right_leg_y",
      "right_leg_z", "rope_ball_x", "rope_ball_y", "rope_ball_z", "rope_extension"};
  CHECK(m.joint_names() == expected);
  const int q_idx[] = {0, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  const int v_idx[] = {0, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
  for (std::size_t k = 0; k < expected.size(); ++k) {
    CHECK(m.joint(k + 1).idx_q == q_idx[k]);
    CHECK(m.joint(k + 1).idx_v == v_idx[k]);
  }
  CHECK(m.total_mass() == Approx(62.0).epsilon(1e-14));
  for (const char* f :
       {"base_link", "left_foot", "right_foot", "master_point", "rope_root", "rope_link1",
        "rope_link2", "rope_anchor", "master_point_fixed", "rope_lower_fixed", "rope_anchor_fixed"})
    CHECK(m.has_frame(f));
  CHECK(m.frame(m.frame_id("rope_anchor")).parent_joint == m.joint_id("rope_extension"));
  CHECK(m.frame(m.frame_id("rope_link1")).parent_joint == m.joint_id("rope_ball_z"));
  CHECK(m.frame(m.frame_id("master_point")).parent_joint == m.joint_id("root_joint"));
  CHECK(m.effort_limit()[m.joint(m.joint_id("rope_extension")).idx_v] == 10000.0);
  CHECK(m.upper_position_limit()[16] == 10.0);
  CHECK(m.lower_position_limit()[9] == 0.4);
}

TEST_CASE("rope biped: reference values at the nominal postures", "[rbd][rope_biped]") {
  // docs/rope_biped.md §3.6.
  const Model m = build_model_from_urdf_file(rbd_test::rope_biped_path());
  Data<double> d(m);
  const Posture postures[] = {
      {0.3, 0.3, {0.16549, 0, 0.53499}, {0.05106, 0, 0.00863}, -31.05, -1.623, 9.372},
      {0.1, 2.0, {0.22562, 0, 2.24871}, {0.05203, 0, 0.03627}, -31.64, -2.213, 9.761},
  };
  for (const Posture& P : postures) {
    INFO("alpha " << P.alpha << ", q_r " << P.qr);
    const Eigen::VectorXd q = nominal(P.alpha, P.qr);
    forward_kinematics(m, d, q);
    update_frame_placements(m, d);
    check_vec(d.oMf[m.frame_id("left_foot")].p, Eigen::Vector3d(0.15, 0.15, 0), 1e-12);
    check_vec(d.oMf[m.frame_id("right_foot")].p, Eigen::Vector3d(0.15, -0.15, 0), 1e-12);
    check_vec(d.oMf[m.frame_id("master_point")].p, Eigen::Vector3d::Zero(), 1e-12);
    check_vec(d.oMf[m.frame_id("rope_anchor")].p, P.anchor, 0.5e-5);
    // Exact: the anchor lies at distance q_r + 0.26 along the rotated z axis.
    check_vec(d.oMf[m.frame_id("rope_anchor")].p,
              (P.qr + 0.26) * Eigen::Vector3d(std::sin(P.alpha), 0, std::cos(P.alpha)), 1e-12);
    check_vec(center_of_mass(m, d, q), P.com, 0.5e-5);
    CHECK(d.mass == Approx(62.0));

    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(16);
    const Eigen::VectorXd tau = rnea(m, d, q, zero, zero);
    INFO("tau " << tau.transpose());
    Eigen::VectorXd want = Eigen::VectorXd::Zero(16);
    want[2] = 608.22;
    want[4] = P.base_my;
    want[8] = 98.1;
    want[11] = 98.1;
    want[13] = P.ball_y;
    want[15] = P.rope;
    const double tol[] = {0,      0, 0.5e-2, 0,      0.5e-2, 0,      0, 0,
                          0.5e-1, 0, 0,      0.5e-1, 0,      0.5e-3, 0, 0.5e-3};
    for (int k = 0; k < 16; ++k) {
      INFO("entry " << k);
      if (want[k] == 0)
        CHECK_THAT(tau[k], WithinAbs(0.0, 1e-12));
      else
        CHECK_THAT(tau[k], WithinAbs(want[k], tol[k]));
    }
    // Exact closed forms: total weight, leg weights, rope-body gravity along the rope.
    CHECK(tau[2] == Approx(62 * 9.81).epsilon(1e-14));
    CHECK(tau[8] == Approx(10 * 9.81).epsilon(1e-14));
    CHECK(tau[15] == Approx(9.81 * std::cos(P.alpha)).epsilon(1e-14));
    // generalized_gravity agrees with rnea(q, 0, 0).
    CHECK(rbd_test::max_abs(generalized_gravity(m, d, q) - tau) < 1e-12);
  }
}

TEST_CASE("rope biped: mass matrix spectrum", "[rbd][rope_biped]") {
  // docs/rope_biped.md §3.1: the rope bodies' spin inertia (2 x 5e-5) gives the smallest one.
  const Model m = build_model_from_urdf_file(rbd_test::rope_biped_path());
  Data<double> d(m);
  const Eigen::MatrixXd M = crba(m, d, nominal(0.3, 0.3));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
  const Eigen::VectorXd ev = es.eigenvalues();
  INFO("eigenvalues " << ev.transpose());
  CHECK(ev.minCoeff() > 0.9e-4);
  CHECK(ev.minCoeff() < 1.1e-4);
  CHECK(ev.maxCoeff() > 60);
  CHECK(ev.maxCoeff() < 70);
}

TEST_CASE("rope biped: moving the right-leg block first in the file leaves q unchanged",
          "[rbd][rope_biped]") {
  // docs/rope_biped.md §3.4: sibling sub-trees are ordered by joint name.
  std::ifstream in(rbd_test::rope_biped_path());
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string xml = ss.str();
  const std::size_t left = xml.find("<!-- =============================== left leg");
  const std::size_t master = xml.find("<!-- ====================== master point");
  const std::size_t right = xml.find("<!-- =============================== right leg");
  const std::size_t ball = xml.find("<!-- ===================== passive ball joint");
  REQUIRE(left != std::string::npos);
  REQUIRE(left < master);
  REQUIRE(master < right);
  REQUIRE(right < ball);
  const std::string swapped = xml.substr(0, left) + xml.substr(right, ball - right) +
                              xml.substr(left, right - left) + xml.substr(ball);
  REQUIRE(swapped.size() == xml.size());
  const Model a = build_model_from_urdf_string(xml);
  const Model b = build_model_from_urdf_string(swapped);
  CHECK(a.joint_names() == b.joint_names());
  CHECK(b.joint(b.joint_id("left_leg_x")).idx_q == 7);
  CHECK(b.joint(b.joint_id("right_leg_x")).idx_q == 10);
  REQUIRE(a.nframes() == b.nframes());
  for (FrameIndex f = 0; f < a.nframes(); ++f) CHECK(a.frame(f).name == b.frame(f).name);
}
