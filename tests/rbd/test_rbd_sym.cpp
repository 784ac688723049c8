// The rbd algorithms traced into belay::sym::Expr: compiled Functions give the
// double results; constant inputs fold to the double results; no branch on values.
#include <catch2/catch.hpp>

#include "belay/sym/function.hpp"
#include "test_models.hpp"

using namespace belay::rbd;
namespace sym = belay::sym;
using sym::Expr;

namespace {

std::vector<double> to_std(const Eigen::VectorXd& x) {
  return std::vector<double>(x.data(), x.data() + x.size());
}

std::vector<Model> models() {
  std::vector<Model> ms;
  ms.push_back(build_model_from_urdf_file(rbd_test::rope_biped_path()));
  ms.push_back(rbd_test::tree_model());
  return ms;
}

double max_diff(const std::vector<double>& a, const Eigen::MatrixXd& b) {
  REQUIRE(a.size() == static_cast<std::size_t>(b.size()));
  double m = 0;
  for (std::size_t k = 0; k < a.size(); ++k) m = std::max(m, std::abs(a[k] - b.data()[k]));
  return m;
}

}  // namespace

TEST_CASE("traced dynamics and kinematics equal the double algorithms", "[rbd][sym]") {
  std::mt19937 rng(41);
  for (const Model& m : models()) {
    INFO(m.name());
    Data<Expr> ds(m);
    const sym::VectorX q = sym::symbols("q", m.nq()), v = sym::symbols("v", m.nv()),
                       a = sym::symbols("a", m.nv());
    const sym::VectorX tau = rnea(m, ds, q, v, a);
    const sym::VectorX h = nonlinear_effects(m, ds, q, v);
    const sym::VectorX g = generalized_gravity(m, ds, q);
    const sym::MatrixX M = crba(m, ds, q);
    const FrameIndex fid = m.frame_id(m.has_frame("rope_anchor") ? "rope_anchor" : "finger");
    const sym::MatrixX J_local = compute_frame_jacobian(m, ds, q, fid, ReferenceFrame::Local);
    const sym::MatrixX J_lwa =
        compute_frame_jacobian(m, ds, q, fid, ReferenceFrame::LocalWorldAligned);
    const sym::MatrixX J_world = compute_frame_jacobian(m, ds, q, fid, ReferenceFrame::World);
    forward_kinematics(m, ds, q);
    const sym::VectorX p = frame_placement(m, ds, fid).p;
    const sym::VectorX com = center_of_mass(m, ds, q);
    const sym::MatrixX Jcom = jacobian_center_of_mass(m, ds, q);
    const Expr T = kinetic_energy(m, ds, q, v);
    const sym::Function f("rbd", {{"q", q}, {"v", v}, {"a", a}},
                          {{"tau", tau},
                           {"h", h},
                           {"g", g},
                           {"M", M},
                           {"J_local", J_local},
                           {"J_lwa", J_lwa},
                           {"J_world", J_world},
                           {"p", p},
                           {"com", com},
                           {"Jcom", Jcom},
                           {"T", T}});
    Data<double> d(m);
    for (int trial = 0; trial < 3; ++trial) {
      const Eigen::VectorXd qn = rbd_test::random_q(m, rng), vn = rbd_test::random_v(m, rng),
                            an = rbd_test::random_v(m, rng);
      const auto out = f({to_std(qn), to_std(vn), to_std(an)});
      CHECK(max_diff(out[0], rnea(m, d, qn, vn, an)) < 1e-11);
      CHECK(max_diff(out[1], nonlinear_effects(m, d, qn, vn)) < 1e-11);
      CHECK(max_diff(out[2], generalized_gravity(m, d, qn)) < 1e-11);
      CHECK(max_diff(out[3], crba(m, d, qn)) < 1e-12);
      CHECK(max_diff(out[4], compute_frame_jacobian(m, d, qn, fid, ReferenceFrame::Local)) < 1e-12);
      CHECK(max_diff(out[5], compute_frame_jacobian(m, d, qn, fid,
                                                    ReferenceFrame::LocalWorldAligned)) < 1e-12);
      CHECK(max_diff(out[6], compute_frame_jacobian(m, d, qn, fid, ReferenceFrame::World)) < 1e-12);
      forward_kinematics(m, d, qn);
      CHECK(max_diff(out[7], frame_placement(m, d, fid).p) < 1e-12);
      CHECK(max_diff(out[8], center_of_mass(m, d, qn)) < 1e-12);
      CHECK(max_diff(out[9], jacobian_center_of_mass(m, d, qn)) < 1e-12);
      CHECK(std::abs(out[10][0] - kinetic_energy(m, d, qn, vn)) < 1e-11);
    }
  }
}

TEST_CASE("constant inputs fold to the double results", "[rbd][sym]") {
  const Model m = build_model_from_urdf_file(rbd_test::rope_biped_path());
  std::mt19937 rng(43);
  const Eigen::VectorXd qn = rbd_test::random_q(m, rng), vn = rbd_test::random_v(m, rng),
                        an = rbd_test::random_v(m, rng);
  Data<Expr> ds(m);
  Data<double> d(m);
  const sym::VectorX tau =
      rnea(m, ds, qn.cast<Expr>().eval(), vn.cast<Expr>().eval(), an.cast<Expr>().eval());
  const Eigen::VectorXd taun = rnea(m, d, qn, vn, an);
  for (int k = 0; k < m.nv(); ++k) {
    REQUIRE(tau[k].is_constant());
    CHECK(tau[k].value() == Approx(taun[k]).margin(1e-12));
  }
}

TEST_CASE("traced integrate / difference, including the small-angle branch", "[rbd][sym]") {
  const Model m = rbd_test::tree_model();
  const sym::VectorX q = sym::symbols("q", m.nq()), v = sym::symbols("v", m.nv()),
                     q1 = sym::symbols("q1", m.nq());
  const sym::VectorX qi = integrate<Expr>(m, q, v);
  const sym::VectorX dq = difference<Expr>(m, q, q1);
  const sym::Function f("lie", {{"q", q}, {"v", v}, {"q1", q1}}, {{"qi", qi}, {"dq", dq}});
  const sym::Function jf = f.jacobian(0, 1);  // d integrate / d v
  std::mt19937 rng(47);
  for (double scale : {1.0, 1e-9, 0.0}) {
    const Eigen::VectorXd qn = rbd_test::random_q(m, rng);
    const Eigen::VectorXd vn = rbd_test::random_v(m, rng, 1.0) * scale;
    const Eigen::VectorXd q1n = integrate<double>(m, qn, vn);
    const auto out = f({to_std(qn), to_std(vn), to_std(q1n)});
    CHECK(max_diff(out[0], q1n) < 1e-14);
    CHECK(max_diff(out[1], difference<double>(m, qn, q1n)) < 1e-12);
    const auto jac = jf({to_std(qn), to_std(vn), to_std(q1n)});
    for (double x : jac[0]) CHECK(std::isfinite(x));
  }
}
