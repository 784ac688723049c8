#include "belay/models/contact_terms.hpp"

#include <cmath>
#include <stdexcept>

#include "belay/rbd.hpp"

namespace belay::models {

using config::Option;
using sym::Expr;
using sym::VectorX;

namespace {

std::array<double, 3> vec3(const config::Options& o, std::string_view key) {
  const auto v = o.get<std::vector<double>>(key);
  if (v.size() != 3) o.fail(key, "expected 3 numbers, got " + std::to_string(v.size()));
  for (double x : v)
    if (!std::isfinite(x)) o.fail(key, "must be finite");
  return {v[0], v[1], v[2]};
}

std::array<double, 3> unit(std::array<double, 3> v, const config::Options& o,
                           std::string_view key) {
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  if (!(n > 0)) o.fail(key, "must not be the zero vector");
  for (double& x : v) x /= n;
  return v;
}

Expr dot(const std::array<double, 3>& a, const Vector3X& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Runs f, turning std::invalid_argument (an unknown name) into a config error at `key`.
template <class F>
auto at_option(const config::Options& o, std::string_view key, F&& f) {
  try {
    return f();
  } catch (const std::invalid_argument& e) {
    o.fail(key, e.what());
  }
}

std::vector<int> joint_indices(const FloatingBase& robot, const config::Options& o,
                               std::string_view key) {
  std::vector<int> r;
  for (const auto& j : o.get<std::vector<std::string>>(key))
    r.push_back(at_option(o, key, [&] { return robot.v_index(j); }));
  return r;
}

std::vector<double> sized(const config::Options& o, std::string_view key, std::size_t n,
                          const std::vector<double>& fallback) {
  const auto numbers = ocp::numbers_from(o, key);
  if (!numbers) return fallback;
  return numbers->sized(n, o, key, std::to_string(n) + " joints");
}

}  // namespace

const char* contact_term_doc(std::string_view plugin) {
  if (plugin == "underactuation") return "Passive DoF of a floating-base robot: tau[j] = 0";
  if (plugin == "torque_bounds") return "Actuated joints: lower <= tau[j] <= upper (URDF effort)";
  if (plugin == "rope_pull_only") return "The rope only pulls: -limit <= tau[rope] <= 0";
  if (plugin == "point_fixed") return "A point (the rope anchor) stays at a world position";
  if (plugin == "contact_surface") return "A point on a plane n.p + d = 0, optionally with a gap";
  if (plugin == "no_slip") return "A contact point does not move: its world velocity is 0";
  if (plugin == "friction_cone") return "A contact force in the linearised friction pyramid";
  if (plugin == "no_force") return "No force at a contact (flight)";
  if (plugin == "workspace_box") return "A point inside a box in a frame of the robot (work space)";
  return "";
}

const FloatingBase& floating_base_of(const ocp::Stage& stage, const config::Options& options) {
  const auto* robot = dynamic_cast<const FloatingBase*>(stage.model);
  if (!robot)
    throw options.error("",
                        "this term needs a floating-base robot model (rope_biped, "
                        "floating_base); the problem's model is '" +
                            (stage.model ? stage.model->name() : std::string("?")) + "'");
  return *robot;
}

// ---- torque rows ------------------------------------------------------------------------------

config::Schema TorqueRows::schema(Kind kind) {
  config::Schema s;
  s.add(ocp::placement_option("intervals"));
  s.add(Option::enumeration("scaling", {"none", "inertia"})
            .default_value("none")
            .doc("inertia: each row (and its bounds) divided by the joint's diagonal mass-matrix "
                 "entry at the neutral configuration, so that rows read as accelerations (the "
                 "rope's spin joint has 1e-4 kg m^2)"));
  switch (kind) {
    case Kind::underactuation:
      s.add(Option::string_vector("joints").doc(
          "Passive one-DoF joints (default: those with URDF effort limit 0); the free-flyer's 6 "
          "rows are always included"));
      s.add(ocp::family_option("underactuation"));
      break;
    case Kind::bounds:
      s.add(Option::string_vector("joints").doc("Joints (default: every actuated joint)"));
      s.add(ocp::numbers_option("lower").doc("Lower bounds (default: -URDF effort limit)"));
      s.add(ocp::numbers_option("upper").doc("Upper bounds (default: +URDF effort limit)"));
      s.add(ocp::family_option("torque_bounds"));
      break;
    case Kind::pull_only:
      s.add(Option::string("joint").default_value("rope_extension").doc("The rope's joint"));
      s.add(Option::real("limit").doc("Largest pull (default: the joint's URDF effort limit)"));
      s.add(Option::real("tolerance")
                .default_value(0.0)
                .doc("Upper bound of tau (0: the rope only pulls)"));
      s.add(ocp::family_option("rope_pull_only"));
      break;
  }
  return s;
}

TorqueRows::TorqueRows(Kind kind, const config::Options& options)
    : TermBase(kind == Kind::underactuation ? "underactuation"
               : kind == Kind::bounds       ? "torque_bounds"
                                            : "rope_pull_only",
               options),
      kind_(kind) {
  needs_controls_ = true;
}

ocp::TermOutput TorqueRows::build(const ocp::Stage& stage) const {
  ocp::TermOutput out;
  if (!stage.has_controls()) return out;
  const FloatingBase& robot = floating_base_of(stage, options_);
  const Eigen::VectorXd& effort = robot.rbd().effort_limit();
  std::vector<int> rows;
  std::vector<double> lo, hi;
  switch (kind_) {
    case Kind::underactuation: {
      if (options_.has("joints")) {
        for (int i = 0; i < 6; ++i) rows.push_back(i);
        for (int j : joint_indices(robot, options_, "joints")) rows.push_back(j);
      } else {
        rows = robot.passive();
      }
      lo.assign(rows.size(), 0.0);
      hi.assign(rows.size(), 0.0);
      break;
    }
    case Kind::bounds: {
      rows = options_.has("joints") ? joint_indices(robot, options_, "joints") : robot.actuated();
      std::vector<double> e;
      for (int j : rows) e.push_back(std::isfinite(effort[j]) ? effort[j] : ocp::inf);
      std::vector<double> minus_e(e);
      for (double& x : minus_e) x = -x;
      lo = sized(options_, "lower", rows.size(), minus_e);
      hi = sized(options_, "upper", rows.size(), e);
      for (std::size_t i = 0; i < rows.size(); ++i)
        if (lo[i] > hi[i])
          options_.fail("lower", "lower > upper for joint " + robot.v_name(rows[i]));
      break;
    }
    case Kind::pull_only: {
      const int j = at_option(options_, "joint",
                              [&] { return robot.v_index(options_.get<std::string>("joint")); });
      const double limit = options_.has("limit") ? options_.get<double>("limit") : effort[j];
      if (!(limit >= 0)) options_.fail("limit", "must be >= 0");
      rows = {j};
      lo = {std::isfinite(limit) ? -limit : -ocp::inf};
      hi = {options_.get<double>("tolerance")};
      break;
    }
  }
  const VectorX tau = robot.tau(stage.x, stage.u);
  out.rows.g.resize(static_cast<Eigen::Index>(rows.size()));
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(rows.size()));
  if (options_.get<std::string>("scaling") == "inertia") {
    rbd::Data<double> d(robot.rbd());
    const Eigen::MatrixXd M = rbd::crba(robot.rbd(), d, rbd::neutral(robot.rbd()));
    for (std::size_t i = 0; i < rows.size(); ++i)
      scale[static_cast<Eigen::Index>(i)] = 1.0 / M(rows[i], rows[i]);
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const double c = scale[static_cast<Eigen::Index>(i)];
    out.rows.g[static_cast<Eigen::Index>(i)] = c * tau[rows[i]];
    lo[i] *= c;
    hi[i] *= c;
  }
  out.rows.lower = lo;
  out.rows.upper = hi;
  return out;
}

// ---- point_fixed ------------------------------------------------------------------------------

config::Schema PointFixed::schema() {
  config::Schema s;
  s.add(ocp::placement_option("all"));
  s.add(Option::string("point").default_value("anchor").doc("The point (contact, point or frame)"));
  s.add(Option::real_vector("position").doc("Its world position (3)"));
  s.add(Option::real_vector("q").doc(
      "Or a configuration (the URDF's nq: base position, quaternion x y z w, joints) whose "
      "forward kinematics gives the position, e.g. the initial q"));
  s.add(ocp::family_option("anchor"));
  return s;
}

PointFixed::PointFixed(const config::Options& options) : TermBase("anchor", options) {
  if (options.has("position") == options.has("q"))
    options.fail("position", "give exactly one of position, q");
  if (options.has("position")) vec3(options, "position");
}

ocp::TermOutput PointFixed::build(const ocp::Stage& stage) const {
  const FloatingBase& robot = floating_base_of(stage, options_);
  const std::string point = options_.get<std::string>("point");
  std::array<double, 3> target{};
  if (options_.has("position")) {
    target = vec3(options_, "position");
  } else {
    const auto q = options_.get<std::vector<double>>("q");
    // In the URDF's layout (with the quaternion) whatever the model's states are; a wrong size or
    // a quaternion the states cannot hold is reported at the option.
    Eigen::VectorXd qs;
    try {
      qs = robot.state_configuration(
          Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size())));
    } catch (const std::invalid_argument& e) {
      options_.fail("q", e.what());
    }
    VectorX x(robot.nx());
    for (int i = 0; i < robot.nx(); ++i) x[i] = Expr(i < robot.nq() ? qs[i] : 0.0);
    const Vector3X p = at_option(options_, "point", [&] { return robot.position(point, x); });
    for (int k = 0; k < 3; ++k) {
      if (!p[k].is_constant()) throw std::logic_error("point_fixed: position did not fold");
      target[k] = p[k].value();
    }
  }
  const Vector3X p = at_option(options_, "point", [&] { return robot.position(point, stage.x); });
  ocp::TermOutput out;
  out.rows.g.resize(3);
  for (int k = 0; k < 3; ++k) out.rows.g[k] = p[k] - target[k];
  out.rows.lower.assign(3, 0.0);
  out.rows.upper.assign(3, 0.0);
  return out;
}

// ---- contact_surface --------------------------------------------------------------------------

config::Schema ContactSurface::schema() {
  config::Schema s;
  s.add(ocp::placement_option("all"));
  s.add(Option::string("point").required().doc("The contact point (e.g. left_foot)"));
  s.add(Option::enumeration("surface", {"plane", "gap"})
            .default_value("plane")
            .doc("plane: n.p + d = 0; gap: the plane without footing for z in the gap"));
  s.add(Option::real_vector("normal").default_value({1.0, 0.0, 0.0}).doc("Plane normal n"));
  s.add(Option::real("offset").default_value(-0.15).doc("Plane offset d (n.p + d = 0)"));
  s.add(Option::interval("gap").doc("gap: the world z range [z_lo, z_hi] without footing"));
  s.add(Option::real("relaxation")
            .default_value(0.01)
            .doc("gap: the factor eps of eps (z - z_lo)(z - z_hi) >= 0 (paper eq. 29)"));
  s.add(Option::real("gap_upper").default_value(1e4).doc("gap: upper bound of that row"));
  s.add(ocp::family_option("contact_surface"));
  return s;
}

ContactSurface::ContactSurface(const config::Options& options)
    : TermBase("contact_surface", options) {
  const auto n = vec3(options, "normal");
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(len > 0)) options.fail("normal", "must not be the zero vector");
  normal_ = n;
  offset_ = options.get<double>("offset");
  gap_ = options.get<std::string>("surface") == "gap";
  if (gap_ && !options.has("gap")) options.fail("gap", "surface gap needs gap: [z_lo, z_hi]");
  if (!gap_ && options.has("gap")) options.fail("gap", "only for surface: gap");
  if (gap_ && !(options.get<double>("relaxation") > 0))
    options.fail("relaxation", "must be positive");
}

std::optional<ocp::Surface> ContactSurface::surface() const {
  const double len = std::sqrt(normal_[0] * normal_[0] + normal_[1] * normal_[1] +
                               normal_[2] * normal_[2]);  // > 0, checked by the constructor
  ocp::Surface s;
  s.normal = {normal_[0] / len, normal_[1] / len, normal_[2] / len};
  s.offset = offset_ / len;
  if (gap_) {
    const auto range = options_.get<config::Interval>("gap");
    s.gap = std::array<double, 2>{range.lower, range.upper};
  }
  return s;
}

ocp::TermOutput ContactSurface::build(const ocp::Stage& stage) const {
  const FloatingBase& robot = floating_base_of(stage, options_);
  const Vector3X p = at_option(options_, "point", [&] {
    return robot.position(options_.get<std::string>("point"), stage.x);
  });
  ocp::TermOutput out;
  out.rows.g.resize(gap_ ? 2 : 1);
  out.rows.g[0] = dot(normal_, p) + offset_;
  out.rows.lower = {0.0};
  out.rows.upper = {0.0};
  if (gap_) {
    const auto range = options_.get<config::Interval>("gap");
    const double eps = options_.get<double>("relaxation");
    out.rows.g[1] = eps * (p[2] - range.lower) * (p[2] - range.upper);
    out.rows.lower.push_back(0.0);
    out.rows.upper.push_back(options_.get<double>("gap_upper"));
  }
  return out;
}

// ---- no_slip ----------------------------------------------------------------------------------

config::Schema NoSlip::schema() {
  config::Schema s;
  s.add(ocp::placement_option("all"));
  s.add(Option::string("point").required().doc("The contact point (e.g. left_foot)"));
  s.add(Option::enumeration("components", {"all", "tangential", "normal"})
            .default_value("all")
            .doc("all: 3 rows (world velocity); tangential: 2 rows in the surface plane; normal: "
                 "1 row along the normal"));
  s.add(Option::real_vector("normal")
            .default_value({1.0, 0.0, 0.0})
            .doc("Surface normal (components tangential or normal)"));
  s.add(ocp::family_option("no_slip"));
  return s;
}

NoSlip::NoSlip(const config::Options& options) : TermBase("no_slip", options) {
  const std::string which = options.get<std::string>("components");
  if (which == "all") return;
  auto n = vec3(options, "normal");
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!(len > 0)) options.fail("normal", "must not be the zero vector");
  for (double& c : n) c /= len;
  if (which == "normal") {
    directions_.push_back(n);
    return;
  }
  // Two unit tangents: n x e with e the world axis least aligned with n, then n x t1.
  int axis = 0;
  for (int i = 1; i < 3; ++i)
    if (std::abs(n[i]) < std::abs(n[axis])) axis = i;
  std::array<double, 3> e{0, 0, 0};
  e[axis] = 1;
  auto cross = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::array<double, 3>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                                 a[0] * b[1] - a[1] * b[0]};
  };
  auto t1 = cross(n, e);
  const double l1 = std::sqrt(t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]);
  for (double& c : t1) c /= l1;
  directions_.push_back(t1);
  directions_.push_back(cross(n, t1));
}

ocp::TermOutput NoSlip::build(const ocp::Stage& stage) const {
  const FloatingBase& robot = floating_base_of(stage, options_);
  const Vector3X v = at_option(options_, "point", [&] {
    return robot.velocity(options_.get<std::string>("point"), stage.x);
  });
  ocp::TermOutput out;
  if (directions_.empty()) {
    out.rows.g = v;
  } else {
    out.rows.g.resize(static_cast<Eigen::Index>(directions_.size()));
    for (std::size_t r = 0; r < directions_.size(); ++r)
      out.rows.g[static_cast<Eigen::Index>(r)] =
          directions_[r][0] * v[0] + directions_[r][1] * v[1] + directions_[r][2] * v[2];
  }
  out.rows.lower.assign(static_cast<std::size_t>(out.rows.g.size()), 0.0);
  out.rows.upper.assign(static_cast<std::size_t>(out.rows.g.size()), 0.0);
  return out;
}

// ---- friction_cone ----------------------------------------------------------------------------

config::Schema FrictionCone::schema() {
  config::Schema s;
  s.add(ocp::placement_option("all"));
  s.add(Option::string("contact").required().doc("The contact whose force is bounded (e.g. left)"));
  s.add(Option::real("mu").required().min(0).doc("Friction coefficient"));
  s.add(Option::enumeration("pyramid", {"inner", "outer"})
            .default_value("inner")
            .doc("inner: mu*sqrt(2)/2, inside the cone (paper eq. 17); outer: mu"));
  s.add(Option::real_vector("normal")
            .default_value({-1.0, 0.0, 0.0})
            .doc("Inward normal: the direction the surface pushes"));
  s.add(Option::real_vector("tangent").default_value({0.0, 0.0, 1.0}).doc("First tangent"));
  s.add(Option::real("F_thr").default_value(0.0).min(0).doc("Least normal force"));
  s.add(Option::real("lower").default_value(-1000.0).doc(
      "Lower bound of every row (the paper code's caps; -.inf for none)"));
  s.add(ocp::family_option("friction_cone"));
  return s;
}

FrictionCone::FrictionCone(const config::Options& options) : TermBase("friction_cone", options) {
  needs_controls_ = true;
  n_ = unit(vec3(options, "normal"), options, "normal");
  t_ = unit(vec3(options, "tangent"), options, "tangent");
  const double nt = n_[0] * t_[0] + n_[1] * t_[1] + n_[2] * t_[2];
  if (std::abs(nt) > 1e-9) options.fail("tangent", "must be orthogonal to the normal");
  b_ = {n_[1] * t_[2] - n_[2] * t_[1], n_[2] * t_[0] - n_[0] * t_[2],
        n_[0] * t_[1] - n_[1] * t_[0]};
  const double mu = options.get<double>("mu");
  m_ = options.get<std::string>("pyramid") == "inner" ? mu * std::sqrt(2.0) / 2.0 : mu;
  f_thr_ = options.get<double>("F_thr");
  lower_ = options.get<double>("lower");
  if (!(lower_ <= -f_thr_)) options.fail("lower", "must be <= -F_thr");
}

ocp::TermOutput FrictionCone::build(const ocp::Stage& stage) const {
  ocp::TermOutput out;
  if (!stage.has_controls()) return out;
  const FloatingBase& robot = floating_base_of(stage, options_);
  const Vector3X F = at_option(options_, "contact", [&] {
    return robot.force(options_.get<std::string>("contact"), stage.u);
  });
  const Expr ft = dot(t_, F), fb = dot(b_, F), fn = dot(n_, F);
  out.rows.g.resize(5);
  out.rows.g << ft - m_ * fn, -ft - m_ * fn, fb - m_ * fn, -fb - m_ * fn, -fn;
  out.rows.lower.assign(5, lower_);
  out.rows.upper = {0.0, 0.0, 0.0, 0.0, -f_thr_};
  return out;
}

// ---- no_force ---------------------------------------------------------------------------------

config::Schema NoForce::schema() {
  config::Schema s;
  s.add(ocp::placement_option("intervals"));
  s.add(Option::string("contact").required().doc("The contact without force (e.g. left)"));
  s.add(ocp::family_option("flight"));
  return s;
}

NoForce::NoForce(const config::Options& options) : TermBase("flight", options) {
  needs_controls_ = true;
}

ocp::TermOutput NoForce::build(const ocp::Stage& stage) const {
  ocp::TermOutput out;
  if (!stage.has_controls()) return out;
  const FloatingBase& robot = floating_base_of(stage, options_);
  out.rows.g = at_option(options_, "contact", [&] {
    return robot.force(options_.get<std::string>("contact"), stage.u);
  });
  out.rows.lower.assign(3, 0.0);
  out.rows.upper.assign(3, 0.0);
  return out;
}

// ---- workspace_box ----------------------------------------------------------------------------

config::Schema WorkspaceBox::schema() {
  config::Schema s;
  s.add(ocp::placement_option("all"));
  s.add(Option::string("point").required().doc("The point (e.g. left_foot)"));
  s.add(Option::string("relative_to")
            .default_value("base_link")
            .doc("The frame whose origin and axes the box is in (default: the base)"));
  s.add(Option::real_vector("lower").required().doc("Lower corner (3)"));
  s.add(Option::real_vector("upper").required().doc("Upper corner (3)"));
  s.add(ocp::family_option("workspace"));
  return s;
}

WorkspaceBox::WorkspaceBox(const config::Options& options) : TermBase("workspace", options) {
  const auto lo = vec3(options, "lower"), hi = vec3(options, "upper");
  for (int k = 0; k < 3; ++k)
    if (lo[k] > hi[k]) options.fail("lower", "lower > upper in component " + std::to_string(k));
}

ocp::TermOutput WorkspaceBox::build(const ocp::Stage& stage) const {
  const FloatingBase& robot = floating_base_of(stage, options_);
  const auto point = options_.get<std::string>("point");
  const auto frame = options_.get<std::string>("relative_to");
  const Vector3X p = at_option(options_, "point", [&] { return robot.position(point, stage.x); });
  const Vector3X o =
      at_option(options_, "relative_to", [&] { return robot.position(frame, stage.x); });
  const Eigen::Matrix<Expr, 3, 3> R =
      at_option(options_, "relative_to", [&] { return robot.rotation(frame, stage.x); });
  const Vector3X r = R.transpose() * (p - o);
  const auto lo = vec3(options_, "lower"), hi = vec3(options_, "upper");
  ocp::TermOutput out;
  out.rows.g = r;
  out.rows.lower = {lo[0], lo[1], lo[2]};
  out.rows.upper = {hi[0], hi[1], hi[2]};
  return out;
}

}  // namespace belay::models
