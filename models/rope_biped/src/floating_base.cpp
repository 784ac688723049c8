#include "belay/models/floating_base.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "belay/rbd.hpp"

namespace belay::models {

using sym::Expr;
using sym::VectorX;

namespace {

std::string list(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "(none)" : s;
}

rbd::Model load(const FloatingBase::Settings& s) {
  if (!s.urdf_xml.empty())
    return rbd::build_model_from_urdf_string(s.urdf_xml, {},
                                             s.urdf_file.empty() ? "<string>" : s.urdf_file);
  if (s.urdf_file.empty()) throw std::invalid_argument(s.name + ": no URDF given");
  return rbd::build_model_from_urdf_file(s.urdf_file);
}

std::vector<NamedPoint> points_from(const config::Options& o, std::string_view key) {
  std::vector<NamedPoint> r;
  const auto& e = o.entry(key);
  const auto* node = std::get_if<config::Node>(&e.value);
  if (!node || !node->is_map()) o.fail(key, "expected a map {name: frame}");
  for (const auto& entry : node->entries()) {
    if (!entry.value.is_scalar())
      throw config::ConfigError(entry.value.location(), o.path(key) + "." + entry.key,
                                "expected a frame name, got " + entry.value.describe());
    r.push_back({entry.key, entry.value.text()});
  }
  return r;
}

}  // namespace

FloatingBase::FloatingBase(Settings settings) : settings_(std::move(settings)) {
  rbd_ = std::make_shared<const rbd::Model>(load(settings_));
  const rbd::Model& m = *rbd_;
  if (m.njoints() < 2 || m.joint(1).type != rbd::JointType::FreeFlyer)
    throw std::invalid_argument(settings_.name + ": the URDF model has no free-flyer root");
  std::vector<std::string> seen;
  auto check = [&](const NamedPoint& p, const char* what) {
    if (p.name.empty())
      throw std::invalid_argument(settings_.name + ": a " + what + " without a name");
    for (const auto& s : seen)
      if (s == p.name)
        throw std::invalid_argument(settings_.name + ": " + what + " '" + p.name +
                                    "' is given twice");
    seen.push_back(p.name);
    if (!m.has_frame(p.frame)) {
      std::vector<std::string> frames;
      for (const auto& f : m.frames()) frames.push_back(f.name);
      throw std::invalid_argument(settings_.name + ": " + what + " '" + p.name +
                                  "': unknown frame '" + p.frame + "'; the URDF has " +
                                  list(frames));
    }
  };
  for (const auto& c : settings_.contacts) check(c, "contact");
  seen.clear();
  for (const auto& p : settings_.points) check(p, "point");
}

config::Schema FloatingBase::schema() {
  using config::Option;
  return {
      Option::string("urdf").doc("The URDF file (relative paths: to the config file's directory)"),
      Option::any("contacts")
          .doc("Point contacts {name: frame}; each adds a control force F_<name>[0..2] (world "
               "axes)"),
      Option::any("points").doc("Extra points {name: frame} with <name>_position/_velocity "
                                "quantities"),
      Option::boolean("normalize_quaternion")
          .default_value(false)
          .doc("Evaluate kinematics and dynamics at rho/|rho| (the ODE integrates raw rho)"),
      Option::enumeration("integration", {"quaternion_ode", "lie_group"})
          .default_value("quaternion_ode")
          .doc("quaternion_ode: the integrator steps the ODE (the paper's); lie_group: the model "
               "steps each interval on the configuration's Lie group"),
      Option::enumeration("orientation", {"quaternion", "mrp"})
          .default_value("quaternion")
          .doc("quaternion: the base orientation as the states q[3..6] (the paper's); mrp: as "
               "r[0..2] = 4 x its modified Rodrigues parameters, no unit-norm direction (one "
               "state fewer; the joints keep their names q[7..])"),
  };
}

namespace {
// The settings the options give, over `defaults` (the URDF path resolved against the config).
FloatingBase::Settings settings_from(const config::Options& o, FloatingBase::Settings s) {
  if (o.has("urdf")) {
    std::filesystem::path p = o.get<std::string>("urdf");
    const std::string& file = o.location("urdf").file;
    if (p.is_relative() && !file.empty() && file.front() != '<')
      p = std::filesystem::path(file).parent_path() / p;
    if (!std::filesystem::exists(p)) o.fail("urdf", "no such file: " + p.string());
    s.urdf_file = p.string();
    s.urdf_xml.clear();
  } else if (s.urdf_file.empty() && s.urdf_xml.empty()) {
    o.fail("urdf", "a URDF file is required");
  }
  if (o.has("contacts")) s.contacts = points_from(o, "contacts");
  if (o.has("points")) s.points = points_from(o, "points");
  s.normalize_quaternion = o.get<bool>("normalize_quaternion");
  s.lie_group = o.get<std::string>("integration") == "lie_group";
  s.mrp = o.get<std::string>("orientation") == "mrp";
  if (s.mrp && s.normalize_quaternion)
    o.fail("normalize_quaternion",
           "has no effect with orientation: mrp (its quaternion is unit at every state)");
  return s;
}
}  // namespace

// A bad URDF, frame name or duplicate is reported at the option that gave it (the URDF is loaded
// once, by the constructor this one delegates to).
FloatingBase::FloatingBase(const config::Options& o, const Settings& defaults) try
    : FloatingBase(settings_from(o, defaults)) {
} catch (const rbd::Error& e) {
  o.fail(o.has("urdf") ? "urdf" : "contacts", e.what());
} catch (const std::invalid_argument& e) {
  const std::string what = e.what();
  o.fail(what.find("point '") != std::string::npos ? "points" : "contacts", what);
}

int FloatingBase::nq() const {
  return rbd_->nq() - (settings_.mrp ? 1 : 0);
}
int FloatingBase::nv() const {
  return rbd_->nv();
}

ocp::VariableSet FloatingBase::states() const {
  const rbd::Model& m = *rbd_;
  ocp::VariableSet s;
  const Eigen::VectorXd q0 = rbd::neutral(m);
  const Eigen::VectorXd &lo = m.lower_position_limit(), &hi = m.upper_position_limit();
  // The free-flyer root is joint 1 (checked by the constructor): q[3..6] is its quaternion.
  for (int i = 0; i < m.nq(); ++i) {
    if (settings_.mrp && i >= 3 && i < 7) {
      if (i == 3) s.add_vector("r", 3, -ocp::inf, ocp::inf, 0.0);  // the identity
      continue;
    }
    s.add("q[" + std::to_string(i) + "]", std::isfinite(lo[i]) ? lo[i] : -ocp::inf,
          std::isfinite(hi[i]) ? hi[i] : ocp::inf, q0[i]);
  }
  // The URDF's velocity limits are left to configs (the paper's are not the URDF's).
  s.add_vector("v", nv());
  return s;
}

ocp::VariableSet FloatingBase::controls() const {
  ocp::VariableSet s;
  s.add_vector("a", nv());
  for (const auto& c : settings_.contacts) s.add_vector("F_" + c.name, 3);
  return s;
}

namespace {
// The unit quaternion (x y z w) of r = 4 sigma (floating_base.hpp).
Eigen::Matrix<Expr, 4, 1> quaternion_of_mrp(const Expr& r0, const Expr& r1, const Expr& r2) {
  const Expr s0 = 0.25 * r0, s1 = 0.25 * r1, s2 = 0.25 * r2;
  const Expr n = s0 * s0 + s1 * s1 + s2 * s2;
  const Expr inv = 1.0 / (1.0 + n);
  Eigen::Matrix<Expr, 4, 1> rho;
  rho << 2.0 * s0 * inv, 2.0 * s1 * inv, 2.0 * s2 * inv, (1.0 - n) * inv;
  return rho;
}
}  // namespace

Eigen::VectorXd FloatingBase::state_configuration(const Eigen::VectorXd& q) const {
  if (q.size() != rbd_->nq())
    throw std::invalid_argument(
        "a configuration of " + settings_.name + " has " + std::to_string(rbd_->nq()) +
        " numbers (base position, quaternion x y z w, joints), got " + std::to_string(q.size()));
  if (!settings_.mrp) return q;
  const Eigen::Vector4d rho = q.segment<4>(3);
  if (std::abs(rho.norm() - 1) > 1e-6)
    throw std::invalid_argument("the quaternion q[3..6] of a configuration has norm " +
                                std::to_string(rho.norm()) + ", not 1");
  if (rho[3] <= -1 + 1e-12)
    throw std::invalid_argument(
        "the quaternion q[3..6] of a configuration is a full turn (w = -1), which orientation: "
        "mrp cannot represent; use -q[3..6], the same orientation");
  Eigen::VectorXd out(nq());
  out.head(3) = q.head(3);
  out.segment(3, 3) = 4.0 * rho.head(3) / (1 + rho[3]);  // r = 4 sigma, sigma = xyz / (1 + w)
  out.tail(nq() - 6) = q.tail(rbd_->nq() - 7);
  return out;
}

VectorX FloatingBase::kinematic_q(const VectorX& x) const {
  if (settings_.mrp) {
    VectorX q(rbd_->nq());
    q.head(3) = x.head(3);
    q.segment(3, 4) = quaternion_of_mrp(x[3], x[4], x[5]);
    q.tail(rbd_->nq() - 7) = x.segment(6, nq() - 6);
    return q;
  }
  VectorX q = x.head(nq());
  if (settings_.normalize_quaternion) {
    const Expr n = sym::sqrt(q[3] * q[3] + q[4] * q[4] + q[5] * q[5] + q[6] * q[6]);
    for (int i = 3; i < 7; ++i) q[i] = q[i] / n;
  }
  return q;
}

VectorX FloatingBase::dynamics(const VectorX& x, const VectorX& u) const {
  const rbd::Model& m = *rbd_;
  const int nq_ = nq(), nv_ = nv();
  VectorX dx(nq_ + nv_);
  const Vector3X vl(x[nq_], x[nq_ + 1], x[nq_ + 2]);
  const Vector3X omega(x[nq_ + 3], x[nq_ + 4], x[nq_ + 5]);
  // The joints' q follow the base's 7 (or, with orientation: mrp, 6) numbers.
  const int shift = m.nq() - nq_;
  if (settings_.mrp) {
    // p' = R(rho(r)) v_lin, r' = [(1 - |s|^2) I + 2 [s]x + 2 s s'] omega with s = r / 4.
    const Eigen::Matrix<Expr, 4, 1> rho = quaternion_of_mrp(x[3], x[4], x[5]);
    const Eigen::Matrix<Expr, 3, 3> R = rbd::quat_to_matrix<Expr>(rho[0], rho[1], rho[2], rho[3]);
    dx.head(3) = R * vl;
    const Vector3X s(0.25 * x[3], 0.25 * x[4], 0.25 * x[5]);
    const Expr n = s.dot(s), sw = s.dot(omega);
    const Vector3X sxw(s[1] * omega[2] - s[2] * omega[1], s[2] * omega[0] - s[0] * omega[2],
                       s[0] * omega[1] - s[1] * omega[0]);
    for (int i = 0; i < 3; ++i) dx[3 + i] = (1.0 - n) * omega[i] + 2.0 * sxw[i] + 2.0 * sw * s[i];
  } else {
    // Base: p' = R(rho) v_lin, rho' = rho (x) (omega/2, 0), with R from the raw rho
    // (docs/rope_biped.md §2).
    const Eigen::Matrix<Expr, 3, 3> R = rbd::quat_to_matrix<Expr>(x[3], x[4], x[5], x[6]);
    dx.head(3) = R * vl;
    Eigen::Matrix<Expr, 4, 1> rho, half_w;
    rho << x[3], x[4], x[5], x[6];
    half_w << 0.5 * omega[0], 0.5 * omega[1], 0.5 * omega[2], Expr(0.0);
    dx.segment(3, 4) = rbd::detail::quat_mul<Expr>(rho, half_w);
  }
  for (std::size_t j = 2; j < m.njoints(); ++j) {
    const rbd::Joint& jt = m.joint(static_cast<rbd::JointIndex>(j));
    const int iq = jt.idx_q - shift;
    if (jt.nq == jt.nv) {
      for (int k = 0; k < jt.nq; ++k) dx[iq + k] = x[nq_ + jt.idx_v + k];
    } else {  // continuous joint stored as (cos, sin): (c, s)' = (-s, c) w
      const Expr c = x[iq], s = x[iq + 1], w = x[nq_ + jt.idx_v];
      dx[iq] = -s * w;
      dx[iq + 1] = c * w;
    }
  }
  dx.tail(nv_) = u.head(nv_);
  return dx;
}

std::optional<VectorX> FloatingBase::discrete_step(const VectorX& x, const VectorX& u,
                                                   const Expr& h) const {
  if (!settings_.lie_group) return std::nullopt;
  const int nq_ = nq(), nv_ = nv();
  const VectorX v = x.segment(nq_, nv_), a = u.head(nv_);
  const VectorX dq = h * (v + (0.5 * h) * a);
  VectorX next(nq_ + nv_);
  if (settings_.mrp) {
    // On the group from rho(r), back to the chart: r = 4 xyz / (1 + w) (w > -1: less than a
    // half turn per interval from an orientation the chart holds).
    const VectorX q = rbd::integrate<Expr>(*rbd_, kinematic_q(x), dq);
    next.head(3) = q.head(3);
    const Expr inv = 4.0 / (1.0 + q[6]);
    for (int i = 0; i < 3; ++i) next[3 + i] = q[3 + i] * inv;
    next.segment(6, nq_ - 6) = q.tail(rbd_->nq() - 7);
  } else {
    next.head(nq_) = rbd::integrate<Expr>(*rbd_, x.head(nq_), dq);
  }
  next.tail(nv_) = v + h * a;
  return next;
}

VectorX FloatingBase::tau(const VectorX& x, const VectorX& u) const {
  const rbd::Model& m = *rbd_;
  rbd::Data<Expr> d(m);
  const VectorX q = kinematic_q(x), v = x.segment(nq(), nv()), a = u.head(nv());
  VectorX t = rbd::rnea(m, d, q, v, a);
  if (settings_.contacts.empty()) return t;
  rbd::compute_joint_jacobians(m, d, q);
  for (std::size_t c = 0; c < settings_.contacts.size(); ++c) {
    const rbd::Matrix6X<Expr> J = rbd::get_frame_jacobian(
        m, d, m.frame_id(settings_.contacts[c].frame), rbd::ReferenceFrame::LocalWorldAligned);
    const Vector3X F = u.segment(nv() + 3 * static_cast<int>(c), 3);
    t -= J.topRows(3).transpose() * F;
  }
  return t;
}

std::string FloatingBase::frame_of(std::string_view point) const {
  for (const auto& c : settings_.contacts)
    if (c.name == point) return c.frame;
  for (const auto& p : settings_.points)
    if (p.name == point) return p.frame;
  if (rbd_->has_frame(point)) return std::string(point);
  std::vector<std::string> names;
  for (const auto& c : settings_.contacts) names.push_back(c.name);
  for (const auto& p : settings_.points) names.push_back(p.name);
  throw std::invalid_argument("unknown point '" + std::string(point) + "'; " + settings_.name +
                              " has " + list(names) + " (or any frame of its URDF)");
}

Vector3X FloatingBase::position(std::string_view point, const VectorX& x) const {
  const rbd::Model& m = *rbd_;
  const rbd::FrameIndex f = m.frame_id(frame_of(point));
  rbd::Data<Expr> d(m);
  rbd::forward_kinematics(m, d, kinematic_q(x));
  return rbd::frame_placement(m, d, f).p;
}

Vector3X FloatingBase::velocity(std::string_view point, const VectorX& x) const {
  const rbd::Model& m = *rbd_;
  const rbd::FrameIndex f = m.frame_id(frame_of(point));
  rbd::Data<Expr> d(m);
  const VectorX v = x.segment(nq(), nv());
  rbd::forward_kinematics(m, d, kinematic_q(x), v);
  rbd::frame_placement(m, d, f);  // get_frame_velocity reads data.frame_placement via oMi
  return rbd::lin(rbd::get_frame_velocity(m, d, f, rbd::ReferenceFrame::LocalWorldAligned));
}

Eigen::Matrix<Expr, 3, 3> FloatingBase::rotation(std::string_view point, const VectorX& x) const {
  const rbd::Model& m = *rbd_;
  const rbd::FrameIndex f = m.frame_id(frame_of(point));
  rbd::Data<Expr> d(m);
  rbd::forward_kinematics(m, d, kinematic_q(x));
  return rbd::frame_placement(m, d, f).R;
}

int FloatingBase::force_index(std::string_view contact) const {
  for (std::size_t c = 0; c < settings_.contacts.size(); ++c)
    if (settings_.contacts[c].name == contact) return nv() + 3 * static_cast<int>(c);
  std::vector<std::string> names;
  for (const auto& c : settings_.contacts) names.push_back(c.name);
  throw std::invalid_argument("unknown contact '" + std::string(contact) + "'; " + settings_.name +
                              " has " + list(names));
}

Vector3X FloatingBase::force(std::string_view contact, const VectorX& u) const {
  const int i = force_index(contact);
  return Vector3X(u[i], u[i + 1], u[i + 2]);
}

int FloatingBase::v_index(std::string_view joint) const {
  const rbd::Model& m = *rbd_;
  if (!m.has_joint(joint) || m.joint(m.joint_id(joint)).nv != 1) {
    std::vector<std::string> names;
    for (std::size_t j = 2; j < m.njoints(); ++j) names.push_back(m.joint(j).name);
    throw std::invalid_argument("unknown joint '" + std::string(joint) + "' (or not one DoF); " +
                                settings_.name + " has " + list(names));
  }
  return m.joint(m.joint_id(joint)).idx_v;
}

std::vector<int> FloatingBase::passive() const {
  std::vector<int> r;
  const Eigen::VectorXd& effort = rbd_->effort_limit();
  for (int i = 0; i < nv(); ++i)
    if (i < 6 || effort[i] == 0.0) r.push_back(i);
  return r;
}

std::vector<int> FloatingBase::actuated() const {
  std::vector<int> r;
  const Eigen::VectorXd& effort = rbd_->effort_limit();
  for (int i = 6; i < nv(); ++i)
    if (effort[i] != 0.0) r.push_back(i);
  return r;
}

std::string FloatingBase::v_name(int index) const {
  return rbd_->v_names().at(index);
}

std::vector<std::string> FloatingBase::quantities() const {
  std::vector<std::string> r{"tau", "com", "base_quaternion"};
  for (const auto& p : settings_.points) {
    r.push_back(p.name + "_position");
    r.push_back(p.name + "_velocity");
  }
  return r;
}

VectorX FloatingBase::quantity(std::string_view name, const VectorX& x, const VectorX& u) const {
  if (name == "tau") {
    if (u.size() < nu()) throw std::invalid_argument("quantity 'tau' needs the controls");
    return tau(x, u);
  }
  if (name == "com") {
    rbd::Data<Expr> d(*rbd_);
    return rbd::center_of_mass(*rbd_, d, kinematic_q(x));
  }
  if (name == "base_quaternion") return kinematic_q(x).segment(3, 4);
  for (const auto& p : settings_.points) {
    if (name == p.name + "_position") return position(p.name, x);
    if (name == p.name + "_velocity") return velocity(p.name, x);
  }
  return ocp::Model::quantity(name, x, u);
}

std::optional<ocp::ModelVisual> FloatingBase::visual() const {
  ocp::ModelVisual v;
  v.urdf_source = settings_.urdf_file.empty() ? "<string>" : settings_.urdf_file;
  if (!settings_.urdf_xml.empty()) {
    v.urdf = settings_.urdf_xml;
  } else {
    std::ifstream is(settings_.urdf_file, std::ios::binary);
    if (!is) throw std::runtime_error(settings_.name + ": cannot read " + settings_.urdf_file);
    std::ostringstream text;
    text << is.rdbuf();
    v.urdf = text.str();
  }
  v.contacts = settings_.contacts;
  v.points = settings_.points;
  auto has = [](const std::vector<NamedPoint>& list, std::string_view name) {
    return std::any_of(list.begin(), list.end(),
                       [&](const NamedPoint& p) { return p.name == name; });
  };
  if (has(settings_.points, "master_point")) {
    if (has(settings_.points, "anchor"))
      v.rope = ocp::ModelVisual::Rope{"master_point", "anchor"};
    else if (has(settings_.contacts, "rope"))
      v.rope = ocp::ModelVisual::Rope{"master_point", "rope"};
  }
  // The free-flyer root is joint 1 (checked by the constructor): q = [p, quaternion, joints].
  // With orientation: mrp the quaternion is no state; the viewer reads the result's quantity.
  const int offset = rbd_->joint(1).idx_q;
  for (int i = 0; i < rbd_->nq(); ++i) {
    const std::string name = "q[" + std::to_string(i) + "]";
    if (i < offset + 3)
      v.base_position.push_back(name);
    else if (i < offset + 7)
      v.base_quaternion.push_back(
          settings_.mrp ? "base_quaternion[" + std::to_string(i - offset - 3) + "]" : name);
    else
      v.joint_positions.push_back(name);
  }
  return v;
}

FloatingBase::Settings rope_biped_settings() {
  FloatingBase::Settings s;
  s.name = "rope_biped";
  s.urdf_file = "rope_biped.urdf (bundled)";
  s.urdf_xml = rope_biped_urdf();
  s.contacts = {{"left", "left_foot"}, {"right", "right_foot"}, {"rope", "rope_anchor"}};
  s.points = {{"left_foot", "left_foot"},
              {"right_foot", "right_foot"},
              {"anchor", "rope_anchor"},
              {"master_point", "master_point"},
              {"base", "base_link"}};
  return s;
}

const char* model_doc(std::string_view plugin) {
  if (plugin == "rope_biped")
    return "The rappelling paper's rope-biped: states q[0..16] v[0..15], controls a[0..15] "
           "F_left F_right F_rope (3 each); inverse dynamics as constraints (quantity tau)";
  return "A floating-base robot from a URDF with point contacts: states q v, controls a and "
         "F_<contact>; inverse dynamics as constraints (quantity tau)";
}

RopeBiped::RopeBiped() : FloatingBase(rope_biped_settings()) {}
RopeBiped::RopeBiped(const config::Options& options)
    : FloatingBase(options, rope_biped_settings()) {}

}  // namespace belay::models
