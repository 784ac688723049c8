// The rope-biped model (models/rope_biped): variables, the ODE against the Lie-group integration of
// models/rbd, the inverse dynamics traced into core/sym against the double algorithms on random
// states, point kinematics against their time derivatives, the reference values of
// docs/rope_biped.md §3.6 through the model's quantities, every contact term's rows, and loading as
// plugins.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include <belay/config.hpp>

#include "belay/models/contact_terms.hpp"
#include "belay/models/floating_base.hpp"
#include "belay/nlp/derivative_check.hpp"
#include "belay/plugin/registry.hpp"
#include "belay/rbd.hpp"
#include "belay/run/replay.hpp"
#include "belay/run/result.hpp"
#include "belay/run/setup.hpp"
#include "belay/sym/function.hpp"

namespace models = belay::models;
namespace ocp = belay::ocp;
namespace rbd = belay::rbd;
namespace sym = belay::sym;
namespace cfg = belay::config;
namespace plugin = belay::plugin;
using Catch::Matchers::Contains;

namespace {

const models::RopeBiped& robot() {
  static const models::RopeBiped r;
  return r;
}

// q_nom of docs/rope_biped.md §3.6 with the ball-y angle alpha and rope length qr.
Eigen::VectorXd q_nominal(double alpha = 0.3, double qr = 0.3) {
  Eigen::VectorXd q(17);
  q << 0, 0, 0, 0, 0, 0, 1, 0.15, 0, 0.5, 0.15, 0, 0.5, 0, alpha, 0, qr;
  return q;
}

Eigen::VectorXd random_vector(std::mt19937& rng, int n, double scale) {
  std::uniform_real_distribution<double> d(-scale, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = d(rng);
  return v;
}

std::vector<double> stdvec(const Eigen::VectorXd& v) {
  return {v.data(), v.data() + v.size()};
}

// A Function of (x, u) with the given outputs, evaluated at numbers.
struct Traced {
  sym::VectorX x = sym::symbols("x", 33), u = sym::symbols("u", 25);
  Eigen::VectorXd operator()(const sym::VectorX& out, const Eigen::VectorXd& xv,
                             const Eigen::VectorXd& uv) const {
    sym::Function f("f", {{"x", x}, {"u", u}}, {{"out", out}});
    const auto r = f({stdvec(xv), stdvec(uv)})[0];
    return Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
  }
};

void check_close(const Eigen::VectorXd& a, const Eigen::VectorXd& b, double tol) {
  REQUIRE(a.size() == b.size());
  for (int i = 0; i < a.size(); ++i) {
    INFO("component " << i << ": " << a[i] << " vs " << b[i]);
    CHECK(std::abs(a[i] - b[i]) <= tol * (1 + std::abs(b[i])));
  }
}

struct StageFixture {
  ocp::VariableSet states = robot().states(), controls = robot().controls(), parameters;
  ocp::Stage stage(bool with_controls = true) const {
    ocp::Stage s;
    s.model = &robot();
    s.states = &states;
    s.controls = &controls;
    s.parameters = &parameters;
    s.x = sym::symbols("x", 33);
    if (with_controls) {
      s.u = sym::symbols("u", 25);
      s.dt = sym::Expr::symbol("dt");
    }
    return s;
  }
};

cfg::Options options(const std::string& yaml, const cfg::Schema& schema) {
  return cfg::validate(cfg::parse(yaml, "t.yaml"), schema, "terms[0].options");
}

// Rows of a term's output at (x, u).
Eigen::VectorXd rows_at(const ocp::TermOutput& out, const ocp::Stage& s, const Eigen::VectorXd& x,
                        const Eigen::VectorXd& u) {
  sym::Function f("g", {{"x", s.x}, {"u", s.u}}, {{"g", out.rows.g}});
  const auto r = f({stdvec(x), stdvec(u)})[0];
  return Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size()));
}

}  // namespace

TEST_CASE("rope_biped: variables, bounds, actuation", "[models][rope_biped]") {
  const auto& r = robot();
  CHECK(r.name() == "rope_biped");
  CHECK(r.nq() == 17);
  CHECK(r.nv() == 16);
  const auto x = r.states(), u = r.controls();
  REQUIRE(x.size() == 33);
  REQUIRE(u.size() == 25);
  CHECK(x[0].name == "q[0]");
  CHECK(x[17].name == "v[0]");
  CHECK(u[16].name == "F_left[0]");
  CHECK(u[19].name == "F_right[0]");
  CHECK(u[24].name == "F_rope[2]");
  CHECK(x[6].guess == 1.0);  // the neutral quaternion
  CHECK(x.index("q[9]") == 9);
  CHECK(x[9].lower == 0.4);  // URDF limits: left leg z [0.4, 0.6], rope [0, 10]
  CHECK(x[9].upper == 0.6);
  CHECK(x[16].upper == 10.0);
  CHECK(r.passive() == std::vector<int>{0, 1, 2, 3, 4, 5, 12, 13, 14});
  CHECK(r.actuated() == std::vector<int>{6, 7, 8, 9, 10, 11, 15});
  CHECK(r.v_index("rope_extension") == 15);
  CHECK(r.force_index("rope") == 22);
  CHECK_THROWS_WITH(r.v_index("knee"), Contains("rope_ball_x"));
  CHECK_THROWS_WITH(r.force_index("hand"), Contains("left, right, rope"));
  CHECK(r.quantities() ==
        std::vector<std::string>{"tau", "com", "base_quaternion", "left_foot_position",
                                 "left_foot_velocity", "right_foot_position", "right_foot_velocity",
                                 "anchor_position", "anchor_velocity", "master_point_position",
                                 "master_point_velocity", "base_position", "base_velocity"});
}

TEST_CASE("rope_biped: the ODE is the Lie-group rate of models/rbd", "[models][rope_biped]") {
  // For a unit quaternion, d/dh integrate(q, v h) at h = 0 is the configuration rate of
  // docs/rope_biped.md §2:
  // p' = R v_lin, rho' = rho (x) (omega/2, 0), joints' = v_joints.
  std::mt19937 rng(7);
  Traced t;
  const sym::VectorX f = robot().dynamics(t.x, t.u);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q = rbd::random_configuration(robot().rbd(), rng);
    q.head(3) = random_vector(rng, 3, 1.0);
    const Eigen::VectorXd v = random_vector(rng, 16, 2.0), a = random_vector(rng, 16, 3.0);
    Eigen::VectorXd xv(33), uv = Eigen::VectorXd::Zero(25);
    xv << q, v;
    uv.head(16) = a;
    const Eigen::VectorXd dx = t(f, xv, uv);
    const double h = 1e-6;
    const Eigen::VectorXd fd = (rbd::integrate<double>(robot().rbd(), q, Eigen::VectorXd(v * h)) -
                                rbd::integrate<double>(robot().rbd(), q, Eigen::VectorXd(-v * h))) /
                               (2 * h);
    check_close(dx.head(17), fd, 1e-6);
    check_close(dx.tail(16), a, 0);
  }
}

TEST_CASE("rope_biped: the Lie-group step is the exact flow for a constant body velocity",
          "[models][rope_biped]") {
  // With a = 0 the body twist is constant: the flow of the ODE is q (+) h v exactly, which the
  // lie_group step gives; compare with RK4 on the ODE with many small steps. The quaternion stays
  // unit (to rounding), also with a != 0.
  auto s = models::rope_biped_settings();
  s.lie_group = true;
  const models::FloatingBase lie(s);
  CHECK_FALSE(robot().discrete_step(sym::symbols("x", 33), sym::symbols("u", 25), sym::Expr(0.1)));
  std::mt19937 rng(21);
  Traced t;
  const sym::Expr h = sym::Expr::symbol("h");
  const auto step = lie.discrete_step(t.x, t.u, h);
  REQUIRE(step);
  sym::Function f("step", {{"x", t.x}, {"u", t.u}, {"h", sym::VectorX::Constant(1, h)}},
                  {{"next", *step}});
  const sym::VectorX ode = lie.dynamics(t.x, t.u);
  for (int trial = 0; trial < 3; ++trial) {
    Eigen::VectorXd xv(33), uv = Eigen::VectorXd::Zero(25);
    xv << rbd::random_configuration(lie.rbd(), rng), random_vector(rng, 16, 2.0);
    xv.head(3) = random_vector(rng, 3, 1.0);
    const double H = 0.05;
    const auto r = f({stdvec(xv), stdvec(uv), {H}})[0];
    const Eigen::Map<const Eigen::VectorXd> next(r.data(), 33);
    Eigen::VectorXd y = xv;  // RK4 on the ODE, 200 steps
    const int n = 200;
    const double dt = H / n;
    for (int k = 0; k < n; ++k) {
      const Eigen::VectorXd k1 = t(ode, y, uv), k2 = t(ode, y + 0.5 * dt * k1, uv),
                            k3 = t(ode, y + 0.5 * dt * k2, uv), k4 = t(ode, y + dt * k3, uv);
      y += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
    check_close(next, y, 1e-9);
    uv.head(16) = random_vector(rng, 16, 50.0);
    const auto r2 = f({stdvec(xv), stdvec(uv), {H}})[0];
    const Eigen::Map<const Eigen::VectorXd> next2(r2.data(), 33);
    CHECK(next2.segment(3, 4).norm() == Approx(1.0).epsilon(1e-12));
    check_close(next2.tail(16), xv.tail(16) + H * uv.head(16), 1e-12);
  }
}

TEST_CASE("rope_biped: traced inverse dynamics equals the double algorithms",
          "[models][rope_biped][sym]") {
  // tau = RNEA(q, v, a) - sum_c J_c^T F_c (docs/rope_biped.md §4.2), on random states, with raw
  // (non-unit) quaternions too: the model does not normalise unless asked.
  std::mt19937 rng(11);
  Traced t;
  const sym::VectorX tau = robot().tau(t.x, t.u);
  const rbd::Model& m = robot().rbd();
  rbd::Data<double> d(m);
  for (int trial = 0; trial < 8; ++trial) {
    Eigen::VectorXd q = rbd::random_configuration(m, rng);
    if (trial % 2) q.segment(3, 4) *= 1.1;
    const Eigen::VectorXd v = random_vector(rng, 16, 2.0), a = random_vector(rng, 16, 5.0);
    const Eigen::VectorXd F = random_vector(rng, 9, 300.0);
    Eigen::VectorXd xv(33), uv(25);
    xv << q, v;
    uv << a, F;
    Eigen::VectorXd expected = rbd::rnea(m, d, q, v, a);
    rbd::compute_joint_jacobians(m, d, q);
    const char* frames[3] = {"left_foot", "right_foot", "rope_anchor"};
    for (int c = 0; c < 3; ++c) {
      const rbd::Matrix6X<double> J = rbd::get_frame_jacobian(
          m, d, m.frame_id(frames[c]), rbd::ReferenceFrame::LocalWorldAligned);
      expected -= J.topRows(3).transpose() * F.segment(3 * c, 3);
    }
    check_close(t(tau, xv, uv), expected, 1e-10);
  }
}

TEST_CASE("rope_biped: point velocities are the time derivatives of point positions",
          "[models][rope_biped]") {
  std::mt19937 rng(5);
  Traced t;
  const sym::VectorX f = robot().dynamics(t.x, t.u);
  for (const char* point : {"left_foot", "right_foot", "anchor", "master_point"}) {
    INFO(point);
    const sym::VectorX p = robot().quantity(std::string(point) + "_position", t.x, t.u);
    const sym::VectorX vel = robot().quantity(std::string(point) + "_velocity", t.x, t.u);
    Eigen::VectorXd xv(33), uv = Eigen::VectorXd::Zero(25);
    xv << rbd::random_configuration(robot().rbd(), rng), random_vector(rng, 16, 1.5);
    const Eigen::VectorXd dx = t(f, xv, uv);
    const double h = 1e-6;
    const Eigen::VectorXd fd = (t(p, xv + h * dx, uv) - t(p, xv - h * dx, uv)) / (2 * h);
    check_close(t(vel, xv, uv), fd, 1e-6);
  }
}

TEST_CASE("rope_biped: the visual description a viewer needs", "[models][rope_biped]") {
  const auto v = robot().visual();
  REQUIRE(v);
  CHECK(v->urdf == models::rope_biped_urdf());
  CHECK(v->urdf_source == "rope_biped.urdf (bundled)");
  CHECK(v->contacts == models::rope_biped_settings().contacts);
  CHECK(v->points == models::rope_biped_settings().points);
  REQUIRE(v->rope);
  CHECK(v->rope->from == "master_point");
  CHECK(v->rope->to == "anchor");
  CHECK(v->base_position == std::vector<std::string>{"q[0]", "q[1]", "q[2]"});
  CHECK(v->base_quaternion == std::vector<std::string>{"q[3]", "q[4]", "q[5]", "q[6]"});
  REQUIRE(v->joint_positions.size() == 10);
  CHECK(v->joint_positions.front() == "q[7]");
  CHECK(v->joint_positions.back() == "q[16]");

  // A floating base from a URDF file: its text is read back; no master point, no rope.
  models::FloatingBase::Settings s;
  s.urdf_file = BELAY_TEST_URDF;
  s.contacts = {{"foot", "left_foot"}};
  const auto f = models::FloatingBase(s).visual();
  REQUIRE(f);
  std::ifstream file(BELAY_TEST_URDF, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  CHECK(f->urdf == text);
  CHECK(f->urdf_source == BELAY_TEST_URDF);
  CHECK(f->contacts == s.contacts);
  CHECK(f->points.empty());
  CHECK_FALSE(f->rope);
}

TEST_CASE("rope_biped: the reference values through the model's quantities",
          "[models][rope_biped]") {
  // docs/rope_biped.md §3.6.
  Traced t;
  Eigen::VectorXd xv(33), uv = Eigen::VectorXd::Zero(25);
  xv << q_nominal(), Eigen::VectorXd::Zero(16);
  const auto q = [&](const char* name) { return t(robot().quantity(name, t.x, t.u), xv, uv); };
  check_close(q("anchor_position"), Eigen::Vector3d(0.16549, 0, 0.53499), 2e-5);
  check_close(q("com"), Eigen::Vector3d(0.05106, 0, 0.00863), 2e-5);
  check_close(q("left_foot_position"), Eigen::Vector3d(0.15, 0.15, 0), 1e-12);
  check_close(q("right_foot_position"), Eigen::Vector3d(0.15, -0.15, 0), 1e-12);
  const Eigen::VectorXd tau = q("tau");
  CHECK(tau[2] == Approx(608.22).margin(0.01));
  CHECK(tau[4] == Approx(-31.05).margin(0.01));
  CHECK(tau[8] == Approx(98.1).margin(0.01));
  CHECK(tau[11] == Approx(98.1).margin(0.01));
  CHECK(tau[13] == Approx(-1.623).margin(0.001));
  CHECK(tau[15] == Approx(9.372).margin(0.001));
  // Pulling along the rope with tension T lowers tau_rope by T, so the rope can pull with
  // tau_rope <= 0 (docs/rope_biped.md §4.2).
  const Eigen::VectorXd tip = q("anchor_position"), master = q("master_point_position");
  const Eigen::VectorXd axis = (tip - master).normalized();
  uv.segment(22, 3) = 500.0 * axis;
  CHECK(q("tau")[15] == Approx(9.372 - 500.0).margin(0.01));
  // The climbing posture (alpha = 0.1, q_r = 2).
  xv.head(17) = q_nominal(0.1, 2.0);
  uv.setZero();
  check_close(q("anchor_position"), Eigen::Vector3d(0.22562, 0, 2.24871), 2e-5);
  CHECK(q("tau")[15] == Approx(9.761).margin(0.001));
}

TEST_CASE("rope_biped: normalize_quaternion evaluates kinematics at the unit quaternion",
          "[models][rope_biped]") {
  auto s = models::rope_biped_settings();
  s.normalize_quaternion = true;
  const models::FloatingBase unit(s);
  Traced t;
  Eigen::VectorXd xv(33), uv = Eigen::VectorXd::Zero(25);
  xv << q_nominal(), Eigen::VectorXd::Zero(16);
  xv.segment(3, 4) << 0.1, 0.2, 0.0, std::sqrt(1 - 0.05);  // a unit quaternion, not identity
  const Eigen::VectorXd p1 = t(unit.quantity("anchor_position", t.x, t.u), xv, uv);
  CHECK(t(robot().quantity("anchor_position", t.x, t.u), xv, uv).isApprox(p1, 1e-12));
  xv.segment(3, 4) *= 1.3;  // same rotation, not unit
  CHECK(t(unit.quantity("anchor_position", t.x, t.u), xv, uv).isApprox(p1, 1e-12));
  CHECK_FALSE(t(robot().quantity("anchor_position", t.x, t.u), xv, uv).isApprox(p1, 1e-3));
}

namespace {
const models::FloatingBase& mrp_robot() {
  static const models::FloatingBase r = [] {
    auto s = models::rope_biped_settings();
    s.mrp = true;
    return models::FloatingBase(s);
  }();
  return r;
}

// The states of the quaternion model and of the mrp one at the same configuration and velocity.
struct SamePoint {
  Eigen::VectorXd xq = Eigen::VectorXd(33), xm = Eigen::VectorXd(32);
  SamePoint(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    xq << q, v;
    xm << mrp_robot().state_configuration(q), v;
  }
};

// A random configuration whose quaternion has w >= 0 (the chart's round trip gives that sign).
Eigen::VectorXd random_q(std::mt19937& rng) {
  Eigen::VectorXd q = rbd::random_configuration(robot().rbd(), rng);
  q.head(3) = random_vector(rng, 3, 1.0);
  if (q[6] < 0) q.segment(3, 4) *= -1;
  return q;
}
}  // namespace

TEST_CASE("rope_biped: orientation mrp has one state fewer and keeps the joints' names",
          "[models][rope_biped][mrp]") {
  const auto& r = mrp_robot();
  CHECK(r.nq() == 16);
  CHECK(r.nx() == 32);
  CHECK(r.rbd().nq() == 17);
  const auto x = r.states();
  REQUIRE(x.size() == 32);
  CHECK(x[3].name == "r[0]");
  CHECK(x[5].name == "r[2]");
  CHECK(x[3].guess == 0.0);  // the identity
  CHECK(std::isinf(x[4].lower));
  CHECK(x.index("q[7]") == 6);
  CHECK(x.index("q[16]") == 15);
  CHECK(x[15].upper == 10.0);  // the rope's URDF limit, as before
  CHECK(x.index("v[0]") == 16);
  CHECK(x.indices("q").size() == 13);
  CHECK(x.find("q[3]") < 0);
  CHECK(r.controls().size() == 25);
  const auto v = r.visual();
  REQUIRE(v);
  CHECK(v->base_quaternion == std::vector<std::string>{"base_quaternion[0]", "base_quaternion[1]",
                                                       "base_quaternion[2]", "base_quaternion[3]"});
  CHECK(v->joint_positions.front() == "q[7]");
  // The configuration's conversion: the rotation vector to first order, errors named.
  Eigen::VectorXd q = q_nominal();
  const double phi = 1e-3;
  q.segment(3, 4) << std::sin(phi / 2), 0, 0, std::cos(phi / 2);
  const Eigen::VectorXd c = r.state_configuration(q);
  REQUIRE(c.size() == 16);
  CHECK(c[3] == Approx(phi).epsilon(1e-6));
  CHECK(c[15] == 0.3);
  CHECK(robot().state_configuration(q) == q);
  q[6] = 2;
  CHECK_THROWS_WITH(r.state_configuration(q), Contains("has norm"));
  q.segment(3, 4) << 0, 0, 0, -1;
  CHECK_THROWS_WITH(r.state_configuration(q), Contains("full turn"));
  CHECK_THROWS_WITH(r.state_configuration(q.head(16)), Contains("17 numbers"));
}

TEST_CASE("rope_biped: orientation mrp gives the quaternion model's kinematics and dynamics",
          "[models][rope_biped][mrp]") {
  // At the same configuration both models give the same inverse dynamics, points, centre of mass
  // and base quaternion; the mrp model's ODE moves the configuration as the quaternion model's
  // does (its rate, mapped through the chart, is the quaternion's rate).
  std::mt19937 rng(17);
  Traced tq;
  sym::VectorX xm = sym::symbols("x", 32);
  const auto& m = mrp_robot();
  auto eval = [&](const sym::VectorX& out, const Eigen::VectorXd& xv, const Eigen::VectorXd& uv) {
    sym::Function f("f", {{"x", xm}, {"u", tq.u}}, {{"out", out}});
    const auto r = f({stdvec(xv), stdvec(uv)})[0];
    return Eigen::VectorXd(
        Eigen::Map<const Eigen::VectorXd>(r.data(), static_cast<Eigen::Index>(r.size())));
  };
  const sym::VectorX fq = robot().dynamics(tq.x, tq.u), fm = m.dynamics(xm, tq.u);
  const sym::VectorX quat_m = m.quantity("base_quaternion", xm, tq.u);
  for (int trial = 0; trial < 6; ++trial) {
    const Eigen::VectorXd q = random_q(rng);
    const SamePoint p(q, random_vector(rng, 16, 2.0));
    Eigen::VectorXd uv(25);
    uv << random_vector(rng, 16, 5.0), random_vector(rng, 9, 300.0);
    check_close(eval(m.tau(xm, tq.u), p.xm, uv), tq(robot().tau(tq.x, tq.u), p.xq, uv), 1e-10);
    for (const char* name : {"com", "anchor_position", "left_foot_velocity", "base_quaternion"}) {
      INFO(name);
      check_close(eval(m.quantity(name, xm, tq.u), p.xm, uv),
                  tq(robot().quantity(name, tq.x, tq.u), p.xq, uv), 1e-10);
    }
    // Rates: position and joints equal; d/dt rho(r) along r' equals rho (x) (omega/2, 0).
    const Eigen::VectorXd dq = tq(fq, p.xq, uv), dm = eval(fm, p.xm, uv);
    check_close(dm.head(3), dq.head(3), 1e-10);
    check_close(dm.segment(6, 10), dq.segment(7, 10), 0);
    check_close(dm.tail(16), dq.tail(16), 0);
    const double h = 1e-6;
    const Eigen::VectorXd fd =
        (eval(quat_m, p.xm + h * dm, uv) - eval(quat_m, p.xm - h * dm, uv)) / (2 * h);
    check_close(fd, dq.segment(3, 4), 1e-7);
  }
}

TEST_CASE("rope_biped: orientation mrp with the Lie-group step", "[models][rope_biped][mrp]") {
  // The step on the group from rho(r), mapped back to the chart, is the quaternion model's step.
  auto sq = models::rope_biped_settings();
  sq.lie_group = true;
  auto sm = sq;
  sm.mrp = true;
  const models::FloatingBase lq(sq), lm(sm);
  Traced tq;
  const sym::VectorX xm = sym::symbols("x", 32);
  const sym::Expr h = sym::Expr::symbol("h");
  const sym::VectorX hv = sym::VectorX::Constant(1, h);
  sym::Function fq("q", {{"x", tq.x}, {"u", tq.u}, {"h", hv}},
                   {{"n", *lq.discrete_step(tq.x, tq.u, h)}});
  sym::Function fm("m", {{"x", xm}, {"u", tq.u}, {"h", hv}},
                   {{"n", *lm.discrete_step(xm, tq.u, h)}});
  std::mt19937 rng(23);
  for (int trial = 0; trial < 4; ++trial) {
    const SamePoint p(random_q(rng), random_vector(rng, 16, 2.0));
    Eigen::VectorXd uv = Eigen::VectorXd::Zero(25);
    uv.head(16) = random_vector(rng, 16, 20.0);
    const auto nq = fq({stdvec(p.xq), stdvec(uv), {0.03}})[0];
    const auto nm = fm({stdvec(p.xm), stdvec(uv), {0.03}})[0];
    Eigen::VectorXd next_q = Eigen::Map<const Eigen::VectorXd>(nq.data(), 33);
    if (next_q[6] < 0) next_q.segment(3, 4) *= -1;  // the same rotation
    const SamePoint expected(next_q.head(17), next_q.tail(16));
    check_close(Eigen::Map<const Eigen::VectorXd>(nm.data(), 32), expected.xm, 1e-10);
  }
}

TEST_CASE("contact terms: rows, bounds and values", "[models][rope_biped][terms]") {
  StageFixture fx;
  const ocp::Stage s = fx.stage();
  Eigen::VectorXd x(33), u = Eigen::VectorXd::Zero(25);
  x << q_nominal(), Eigen::VectorXd::Zero(16);

  models::Underactuation ua(options("{}", models::Underactuation::schema()));
  auto out = ua.build(s);
  CHECK(ua.family() == "underactuation");
  CHECK(ua.needs_controls());
  REQUIRE(out.rows.g.size() == 9);
  CHECK(out.rows.upper == std::vector<double>(9, 0.0));
  CHECK(rows_at(out, s, x, u)[2] == Approx(608.22).margin(0.01));  // tau_z of the base
  CHECK(ua.build(fx.stage(false)).rows.g.size() == 0);             // not at the final node

  models::TorqueBounds tb(options("joints: [left_leg_z, rope_extension]\nlower: [-5, -7]",
                                  models::TorqueBounds::schema()));
  out = tb.build(s);
  REQUIRE(out.rows.g.size() == 2);
  CHECK(out.rows.lower == std::vector<double>{-5, -7});
  CHECK(out.rows.upper == std::vector<double>{1000, 10000});  // URDF effort limits
  CHECK(rows_at(out, s, x, u)[1] == Approx(9.372).margin(0.001));
  models::TorqueBounds all(options("{}", models::TorqueBounds::schema()));
  CHECK(all.build(s).rows.g.size() == 7);

  models::RopePullOnly rp(options("{}", models::RopePullOnly::schema()));
  out = rp.build(s);
  REQUIRE(out.rows.g.size() == 1);
  CHECK(out.rows.lower == std::vector<double>{-10000});
  CHECK(out.rows.upper == std::vector<double>{0});

  models::PointFixed pf(
      options("q: [0, 0, 0, 0, 0, 0, 1, 0.15, 0, 0.5, 0.15, 0, 0.5, 0, 0.3, 0, "
              "0.3]",
              models::PointFixed::schema()));
  ocp::Stage final_node = s;  // the same symbols, without controls
  final_node.u = sym::VectorX(0);
  final_node.dt = sym::Expr();
  out = pf.build(final_node);  // kinematic: on every node
  CHECK(rows_at(out, s, x, u).norm() < 1e-12);
  x[14] = 0.4;  // swing the rope: the anchor moves
  CHECK(rows_at(out, s, x, u).norm() > 1e-3);
  x[14] = 0.3;

  models::ContactSurface plane(options("point: left_foot", models::ContactSurface::schema()));
  out = plane.build(s);
  REQUIRE(out.rows.g.size() == 1);
  CHECK(rows_at(out, s, x, u)[0] == Approx(0).margin(1e-12));  // x = 0.15 on the wall
  models::ContactSurface gap(options("point: right_foot\nsurface: gap\ngap: [-2.5, -1.5]",
                                     models::ContactSurface::schema()));
  out = gap.build(s);
  REQUIRE(out.rows.g.size() == 2);
  CHECK(rows_at(out, s, x, u)[1] == Approx(0.01 * 2.5 * 1.5));  // z = 0, above the gap
  CHECK(out.rows.upper[1] == 1e4);
  // what a viewer draws: the plane with a unit normal, and the gap
  REQUIRE(plane.surface());
  CHECK(plane.surface()->normal == std::array<double, 3>{1, 0, 0});
  CHECK(plane.surface()->offset == -0.15);
  CHECK_FALSE(plane.surface()->gap);
  models::ContactSurface tilted(
      options("point: left_foot\nnormal: [0, 3, 4]\noffset: -1", models::ContactSurface::schema()));
  CHECK(tilted.surface()->normal == std::array<double, 3>{0, 0.6, 0.8});
  CHECK(tilted.surface()->offset == Approx(-0.2));
  REQUIRE(gap.surface()->gap);
  CHECK(*gap.surface()->gap == std::array<double, 2>{-2.5, -1.5});

  models::NoSlip ns(options("point: left_foot", models::NoSlip::schema()));
  out = ns.build(s);
  REQUIRE(out.rows.g.size() == 3);
  x[17 + 2] = 0.7;  // base moving up: the foot moves up too
  CHECK(rows_at(out, s, x, u)[2] == Approx(0.7));
  // Components: 2 tangential rows (orthonormal, in the plane of the normal) or 1 normal row.
  models::NoSlip tangential(options("point: left_foot\ncomponents: tangential\nnormal: [2, 0, 0]",
                                    models::NoSlip::schema()));
  models::NoSlip normal(
      options("point: left_foot\ncomponents: normal\nnormal: [2, 0, 0]", models::NoSlip::schema()));
  REQUIRE(tangential.build(s).rows.g.size() == 2);
  REQUIRE(normal.build(s).rows.g.size() == 1);
  CHECK(tangential.build(s).rows.upper == std::vector<double>(2, 0.0));
  x.segment(17, 3) << 0.3, -0.4, 0.7;  // base translating: the foot has the same velocity
  const Eigen::VectorXd full = rows_at(out, s, x, u);
  const Eigen::VectorXd t = rows_at(tangential.build(s), s, x, u);
  CHECK(rows_at(normal.build(s), s, x, u)[0] == Approx(full[0]));  // along the unit normal
  CHECK(t.norm() == Approx(full.tail<2>().norm()));                // the rest, in any basis
  x[17] = 0;  // moving along the normal only: no tangential rows are violated
  CHECK(rows_at(tangential.build(s), s, x, u).norm() > 0.5);
  x.segment(17, 3) << 0.3, 0, 0;
  CHECK(rows_at(tangential.build(s), s, x, u).norm() < 1e-12);
  x.segment(17, 3).setZero();

  models::FrictionCone fc(options("contact: left\nmu: 1.0", models::FrictionCone::schema()));
  out = fc.build(s);
  REQUIRE(out.rows.g.size() == 5);
  CHECK(out.rows.lower == std::vector<double>(5, -1000.0));
  u.segment(16, 3) << -300, 10, 50;  // wall pushes along -x; f = (50, 10, 300) in (t, b, n)
  const double m = std::sqrt(2.0) / 2;
  const Eigen::VectorXd cone = rows_at(out, s, x, u);
  check_close(cone,
              (Eigen::VectorXd(5) << 50 - m * 300, -50 - m * 300, 10 - m * 300, -10 - m * 300, -300)
                  .finished(),
              1e-12);
  CHECK(fc.build(fx.stage(false)).rows.g.size() == 0);

  models::NoForce nf(options("contact: right", models::NoForce::schema()));
  out = nf.build(s);
  REQUIRE(out.rows.g.size() == 3);
  u.segment(19, 3) << 1, 2, 3;
  CHECK(rows_at(out, s, x, u) == Eigen::Vector3d(1, 2, 3));

  models::WorkspaceBox wb(
      options("point: left_foot\nlower: [-0.3, 0.1, -0.1]\nupper: [0.3, 0.25, "
              "0.01]",
              models::WorkspaceBox::schema()));
  out = wb.build(s);
  CHECK(rows_at(out, s, x, u).isApprox(Eigen::Vector3d(0.15, 0.15, 0.0), 1e-12));
}

TEST_CASE("contact terms: bad options are config errors at the option",
          "[models][rope_biped][terms][errors]") {
  StageFixture fx;
  auto error_of = [](auto&& f) -> cfg::ConfigError {
    try {
      f();
    } catch (const cfg::ConfigError& e) {
      return e;
    }
    FAIL("no ConfigError");
    return cfg::ConfigError({}, "", "");
  };
  auto e = error_of([&] {
    models::NoSlip t(options("point: left_hand", models::NoSlip::schema()));
    (void)t.build(fx.stage());
  });
  CHECK(e.key() == "terms[0].options.point");
  CHECK_THAT(e.message(), Contains("left_foot"));
  e = error_of([&] {
    models::TorqueBounds t(options("joints: [knee]", models::TorqueBounds::schema()));
    (void)t.build(fx.stage());
  });
  CHECK(e.key() == "terms[0].options.joints");
  e = error_of([] { models::PointFixed t(options("{}", models::PointFixed::schema())); });
  CHECK_THAT(e.message(), Contains("exactly one of position, q"));
  e = error_of([&] {
    models::PointFixed t(options("q: [0, 0, 0]", models::PointFixed::schema()));
    (void)t.build(fx.stage());
  });
  CHECK(e.key() == "terms[0].options.q");
  CHECK_THAT(e.message(), Contains("17 numbers") && Contains("got 3"));
  e = error_of([] {
    models::FrictionCone t(
        options("contact: left\nmu: 1\ntangent: [1, 0, 0]", models::FrictionCone::schema()));
  });
  CHECK(e.key() == "terms[0].options.tangent");
  e = error_of([] {
    models::NoSlip t(options("point: left_foot\ncomponents: normal\nnormal: [0, 0, 0]",
                             models::NoSlip::schema()));
  });
  CHECK(e.key() == "terms[0].options.normal");
  e = error_of([] {
    models::NoSlip t(options("point: left_foot\ncomponents: sideways", models::NoSlip::schema()));
  });
  CHECK(e.key() == "terms[0].options.components");
  // Another model: the term says which models it needs.
  const ocp::VariableSet none;
  ocp::Stage other = fx.stage();
  struct Dummy : ocp::Model {
    std::string name() const override { return "dummy"; }
    ocp::VariableSet states() const override { return {}; }
    ocp::VariableSet controls() const override { return {}; }
    sym::VectorX dynamics(const sym::VectorX& x, const sym::VectorX&) const override { return x; }
  } dummy;
  other.model = &dummy;
  e = error_of([&] {
    models::NoForce t(options("contact: left", models::NoForce::schema()));
    (void)t.build(other);
  });
  CHECK_THAT(e.message(), Contains("'dummy'") && Contains("rope_biped"));
}

TEST_CASE("rope_biped and the contact terms load as plugins", "[models][rope_biped][plugins]") {
  const auto o = plugin::SearchOptions::only({BELAY_TEST_PLUGIN_DIR});
  const plugin::Registry registry(o);
  auto model = registry.create<ocp::Model>("model", "rope_biped");
  REQUIRE(model);
  CHECK(model->states().size() == 33);
  // A term from one plugin library recognises the model made by another (RTTI across plugins).
  auto term = registry.create<ocp::Term>("term", "underactuation");
  const ocp::VariableSet states = model->states(), controls = model->controls(), parameters;
  ocp::Stage s;
  s.model = model.get();
  s.states = &states;
  s.controls = &controls;
  s.parameters = &parameters;
  s.x = sym::symbols("x", 33);
  s.u = sym::symbols("u", 25);
  s.dt = sym::Expr::symbol("dt");
  CHECK(term->build(s).rows.g.size() == 9);
  for (const char* name : {"torque_bounds", "rope_pull_only", "point_fixed", "contact_surface",
                           "no_slip", "friction_cone", "no_force", "workspace_box"})
    CHECK(registry.find("term", name).name == name);
  // floating_base: any URDF, contacts and points from the options.
  auto fb = registry.create<ocp::Model>(
      "model", "floating_base",
      cfg::parse("urdf: " + std::string(BELAY_TEST_URDF) + "\ncontacts: {foot: left_foot}",
                 "m.yaml"),
      "model.options");
  CHECK(fb->controls().size() == 16 + 3);
  try {
    (void)registry.create<ocp::Model>("model", "rope_biped",
                                      cfg::parse("contacts: {hand: left_hand}", "m.yaml"),
                                      "model.options");
    FAIL("no ConfigError");
  } catch (const cfg::ConfigError& e) {
    CHECK(e.key() == "model.options.contacts");
    CHECK_THAT(e.message(), Contains("unknown frame 'left_hand'"));
  }
}

TEST_CASE("rope_biped: the rappelling NLP's derivatives equal finite differences",
          "[models][rope_biped][derivatives]") {
  // The short jump of tests/cli/data/mini_jump.yaml (every contact term, the paper's boxes), at
  // random points near the initial guess: gradient, Jacobian and Lagrangian Hessian; also with
  // the Lie-group step and with the orientation as r (mini_jump_mrp.yaml).
  const auto o = plugin::SearchOptions::only({BELAY_TEST_PLUGIN_DIR});
  plugin::Registry registry(o);
  belay::run::Setup s = belay::run::load_setup(BELAY_TEST_MINI_JUMP, {}, registry);
  auto d = s.transcription->transcribe(*s.problem, s.integrator);
  std::vector<double> x0(static_cast<std::size_t>(d->nlp().n_var()));
  d->nlp().initial_guess(x0);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (int trial = 0; trial < 6; ++trial) {
    if (trial == 2) {  // the same with the Lie-group step in the continuity rows
      s = belay::run::load_setup(BELAY_TEST_MINI_JUMP, {"model.options.integration=lie_group"},
                                 registry);
      d = s.transcription->transcribe(*s.problem, s.integrator);
    }
    if (trial >= 4) {  // the base orientation as r (orientation: mrp), with either step
      s = belay::run::load_setup(BELAY_TEST_MINI_JUMP_MRP,
                                 {trial == 4 ? "model.options.integration=quaternion_ode"
                                             : "model.options.integration=lie_group"},
                                 registry);
      d = s.transcription->transcribe(*s.problem, s.integrator);
      x0.resize(static_cast<std::size_t>(d->nlp().n_var()));
      d->nlp().initial_guess(x0);
    }
    auto& nlp = d->nlp();
    std::vector<double> x = x0;
    for (double& v : x) v += 0.05 * noise(rng) * (1 + std::abs(v));
    belay::nlp::DerivativeCheckOptions opt;
    opt.lambda.resize(static_cast<std::size_t>(nlp.n_con()));
    for (double& l : opt.lambda) l = noise(rng);
    const auto report = belay::nlp::check_derivatives(nlp, x, opt);
    INFO(report.summary());
    CHECK(report.ok);
    CHECK(report.jacobian.checked);
    CHECK(report.hessian.checked);
  }
}

namespace {
// The largest violation per family of `config`'s rows at a saved result's decision vector.
std::map<std::string, double> replayed(const nlohmann::json& result, plugin::Registry& registry,
                                       const char* config = nullptr, double* bounds = nullptr) {
  belay::run::Setup s = config ? belay::run::load_setup(config, {}, registry)
                               : belay::run::setup_from_result(result, registry);
  auto d = s.transcription->transcribe(*s.problem, s.integrator);
  const auto z = result["decision_vector"].get<std::vector<double>>();
  const belay::run::ReplayReport rep = belay::run::replay(d->nlp(), z);
  std::map<std::string, double> worst;
  for (const auto& f : rep.families) worst[f.family] = f.max_violation;
  if (bounds) *bounds = rep.bound_violation;
  return worst;
}

// Solves a short-jump config, writes its result.json and reads it back.
nlohmann::json solve_short_jump(const char* config, plugin::Registry& registry, const char* dir) {
  belay::run::Setup s = belay::run::load_setup(config, {}, registry);
  auto d = s.transcription->transcribe(*s.problem, s.integrator);
  const belay::nlp::Result r = s.solver->solve(d->nlp());
  INFO(r.stats.status << " after " << r.stats.iterations << " iterations");
  REQUIRE(r.stats.success);
  const auto out = std::filesystem::temp_directory_path() / dir;
  belay::run::write_result(out, s, *d, r);
  std::ifstream is(out / "result.json");
  return nlohmann::json::parse(is);
}

// What the issue asks a replay to show, on the saved result's rows.
void check_replay_holds(const std::map<std::string, double>& worst_in, double bounds) {
  auto worst = worst_in;
  for (const char* f : {"rope_pull_only", "anchor", "contact_surface", "no_slip", "friction_cone",
                        "flight", "torque_bounds"}) {
    INFO(f);
    REQUIRE(worst.contains(f));
    CHECK(worst[f] <= 1e-6);
  }
  CHECK(worst["underactuation"] <= 1e-5);
  CHECK(worst["continuity"] <= 1e-5);
  CHECK(bounds <= 1e-8);
}

// Solves, then checks the replay of the saved result on its own rows, and that the rope's own
// torque (from the saved quantities) pulls, tau_rope <= 0, at every interval. Returns the result.
nlohmann::json solve_and_replay(const char* config, plugin::Registry& registry, const char* dir) {
  const auto result = solve_short_jump(config, registry, dir);
  double bounds = 0;
  check_replay_holds(replayed(result, registry, nullptr, &bounds), bounds);
  const auto& tau = result["quantities"]["tau"];
  for (std::size_t k = 0; k + 1 < tau.size(); ++k) CHECK(tau[k][15].get<double>() <= 1e-6);
  return result;
}
}  // namespace

TEST_CASE("rope_biped: the regularized short jump converges and its replay holds",
          "[models][rope_biped][solve]") {
  // Ipopt's word is not taken: the saved result is rebuilt from result.json and every row is
  // evaluated again. The rope never pushes, the anchor stays put, stance feet stay on the wall
  // without slipping and inside the cone, flight feet carry no force, passive joints no torque.
  const auto o = plugin::SearchOptions::only({BELAY_TEST_PLUGIN_DIR});
  plugin::Registry registry(o);
  const auto result =
      solve_and_replay(BELAY_TEST_MINI_JUMP_REGULARIZED, registry, "belay_test_mini_jump");
  // result.json carries what a viewer draws: the model's description and the terms' wall.
  const auto v = ocp::model_visual_from_json(result.at("visual").at("model"));
  CHECK(v == *robot().visual());
  REQUIRE(result["visual"]["surfaces"].size() >= 1);
  CHECK(ocp::surface_from_json(result["visual"]["surfaces"][0]).normal ==
        std::array<double, 3>{1, 0, 0});
}

TEST_CASE("rope_biped: the short jump without redundant stance rows converges, no regularization",
          "[models][rope_biped][solve]") {
  // jump_improved.yaml's change on the short jump: the plane row at touch-down only. The
  // unchanged formulation (mini_jump.yaml) does not converge in 1000 iterations; this one does,
  // with the same cost. Its replay holds on its own rows, and on mini_jump.yaml's — the paper's —
  // too: there the stance feet are within 1 mm of the wall at every stance node.
  const auto o = plugin::SearchOptions::only({BELAY_TEST_PLUGIN_DIR});
  plugin::Registry registry(o);
  const auto result =
      solve_and_replay(BELAY_TEST_MINI_JUMP_IMPROVED, registry, "belay_test_mini_jump_improved");
  auto paper = replayed(result, registry, BELAY_TEST_MINI_JUMP);
  CHECK(paper["contact_surface"] > 0);  // not imposed between touch-downs: the feet may drift
  CHECK(paper["contact_surface"] <= 1e-3);
  paper["contact_surface"] = 0;  // checked above, to 1 mm
  check_replay_holds(paper, 0);
}

TEST_CASE("rope_biped: the short jump with orientation mrp reaches the quaternion model's optimum",
          "[models][rope_biped][solve][mrp]") {
  // mini_jump_improved.yaml in the coordinates r instead of q[3..6]: the same problem, so the
  // same cost and motion; its replay holds on its own rows.
  const auto o = plugin::SearchOptions::only({BELAY_TEST_PLUGIN_DIR});
  plugin::Registry registry(o);
  const auto quat = solve_short_jump(BELAY_TEST_MINI_JUMP_IMPROVED, registry, "belay_test_mj_q");
  const auto mrp = solve_and_replay(BELAY_TEST_MINI_JUMP_MRP, registry, "belay_test_mj_mrp");
  const double fq = quat["stats"]["objective"].get<double>();
  const double fm = mrp["stats"]["objective"].get<double>();
  CHECK(fm == Approx(fq).epsilon(1e-6));
  CHECK_FALSE(mrp["states"].contains("q[3]"));
  const auto& rho = mrp["quantities"]["base_quaternion"];
  const auto& states = quat["states"];
  REQUIRE(rho.size() == states["q[3]"].size());
  double worst = 0;
  for (std::size_t k = 0; k < rho.size(); ++k)
    for (int i = 0; i < 4; ++i)
      worst =
          std::max(worst, std::abs(rho[k][static_cast<std::size_t>(i)].get<double>() -
                                   states["q[" + std::to_string(3 + i) + "]"][k].get<double>()));
  CHECK(worst <= 1e-4);
  for (const char* name : {"q[0]", "q[2]", "q[16]"}) {
    INFO(name);
    for (std::size_t k = 0; k < rho.size(); ++k)
      CHECK(mrp["states"][name][k].get<double>() ==
            Approx(states[name][k].get<double>()).margin(1e-4));
  }
  // normalize_quaternion has nothing to do on a unit quaternion: refused at the option.
  CHECK_THROWS_WITH(belay::run::load_setup(BELAY_TEST_MINI_JUMP_MRP,
                                           {"model.options.normalize_quaternion=true"}, registry),
                    Contains("normalize_quaternion") && Contains("orientation: mrp"));
}
