#include "belay/rbd/model.hpp"

#include <cmath>
#include <sstream>

#include "belay/rbd/algorithms.hpp"
#include "belay/rbd/configuration.hpp"

namespace belay::rbd {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

int joint_nq(JointType t) {
  switch (t) {
    case JointType::FreeFlyer:
      return 7;
    case JointType::RevoluteUnbounded:
      return 2;
    case JointType::Revolute:
    case JointType::Prismatic:
      return 1;
    case JointType::Universe:
      break;
  }
  return 0;
}

int joint_nv(JointType t) {
  switch (t) {
    case JointType::FreeFlyer:
      return 6;
    case JointType::RevoluteUnbounded:
    case JointType::Revolute:
    case JointType::Prismatic:
      return 1;
    case JointType::Universe:
      break;
  }
  return 0;
}

template <typename V>
V append(const V& a, const V& b) {
  V r(a.size() + b.size());
  r << a, b;
  return r;
}

std::string known_list(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t k = 0; k < names.size(); ++k) {
    if (k) s += ", ";
    s += names[k];
  }
  return s;
}

}  // namespace

const char* to_string(JointType t) {
  switch (t) {
    case JointType::Universe:
      return "universe";
    case JointType::FreeFlyer:
      return "free-flyer";
    case JointType::Revolute:
      return "revolute";
    case JointType::RevoluteUnbounded:
      return "revolute-unbounded";
    case JointType::Prismatic:
      return "prismatic";
  }
  return "?";
}

const char* to_string(FrameType t) {
  switch (t) {
    case FrameType::OpFrame:
      return "OP_FRAME";
    case FrameType::Joint:
      return "JOINT";
    case FrameType::FixedJoint:
      return "FIXED_JOINT";
    case FrameType::Body:
      return "BODY";
  }
  return "?";
}

const char* to_string(ReferenceFrame rf) {
  switch (rf) {
    case ReferenceFrame::Local:
      return "LOCAL";
    case ReferenceFrame::LocalWorldAligned:
      return "LOCAL_WORLD_ALIGNED";
    case ReferenceFrame::World:
      return "WORLD";
  }
  return "?";
}

Model::Model() {
  Joint universe;
  universe.name = "universe";
  universe.type = JointType::Universe;
  joints_.push_back(universe);
  Frame f;
  f.name = "universe";
  f.type = FrameType::FixedJoint;
  frames_.push_back(f);
}

JointIndex Model::add_joint(JointIndex parent, JointType type, const Eigen::Vector3d& axis,
                            const SE3<double>& placement, const std::string& name,
                            const JointLimits& limits, FrameIndex parent_frame) {
  if (parent >= joints_.size())
    throw ModelError("add_joint '" + name + "': parent joint index " + std::to_string(parent) +
                     " out of range");
  if (type == JointType::Universe)
    throw ModelError("add_joint '" + name + "': cannot add a universe joint");
  if (has_joint(name)) throw ModelError("add_joint: a joint named '" + name + "' already exists");
  if (parent_frame >= frames_.size())
    throw ModelError("add_joint '" + name + "': parent frame index out of range");
  if (!placement.R.allFinite() || !placement.p.allFinite())
    throw ModelError("add_joint '" + name + "': non-finite placement");
  Joint j;
  j.name = name;
  j.type = type;
  j.parent = parent;
  j.placement = placement;
  j.nq = joint_nq(type);
  j.nv = joint_nv(type);
  j.idx_q = nq_;
  j.idx_v = nv_;
  j.placement_rotation_identity = placement.R == Eigen::Matrix3d::Identity();
  if (type != JointType::FreeFlyer) {
    if (!axis.allFinite()) throw ModelError("add_joint '" + name + "': non-finite axis");
    const double n = axis.norm();
    if (!(n > 1e-12)) throw ModelError("add_joint '" + name + "': zero axis");
    const Eigen::Vector3d u = axis / n;
    // As Pinocchio: an axis (approximately) equal to a unit axis selects the specialised joint.
    if (axis.isApprox(Eigen::Vector3d::UnitX())) {
      j.axis_kind = AxisKind::X;
      j.axis = Eigen::Vector3d::UnitX();
    } else if (axis.isApprox(Eigen::Vector3d::UnitY())) {
      j.axis_kind = AxisKind::Y;
      j.axis = Eigen::Vector3d::UnitY();
    } else if (axis.isApprox(Eigen::Vector3d::UnitZ())) {
      j.axis_kind = AxisKind::Z;
      j.axis = Eigen::Vector3d::UnitZ();
    } else {
      j.axis_kind = AxisKind::Unaligned;
      j.axis = u;
    }
  }
  // Limits.
  auto fill = [&](const Eigen::VectorXd& given, int n, double dflt, const char* what) {
    if (given.size() == 0) return Eigen::VectorXd::Constant(n, dflt).eval();
    if (given.size() != n)
      throw ModelError("add_joint '" + name + "': " + what + " limit has size " +
                       std::to_string(given.size()) + ", expected " + std::to_string(n));
    if (given.array().isNaN().any())
      throw ModelError("add_joint '" + name + "': NaN in " + what + " limit");
    return given;
  };
  Eigen::VectorXd lo = fill(limits.lower_position, j.nq, -kInf, "lower position");
  Eigen::VectorXd hi = fill(limits.upper_position, j.nq, kInf, "upper position");
  if (type == JointType::FreeFlyer && limits.lower_position.size() == 0)
    lo.tail<4>().setConstant(-1.01);
  if (type == JointType::FreeFlyer && limits.upper_position.size() == 0)
    hi.tail<4>().setConstant(1.01);
  if (type == JointType::RevoluteUnbounded && limits.lower_position.size() == 0)
    lo.setConstant(-1.01);
  if (type == JointType::RevoluteUnbounded && limits.upper_position.size() == 0)
    hi.setConstant(1.01);
  lower_ = append(lower_, lo);
  upper_ = append(upper_, hi);
  effort_ = append(effort_, fill(limits.effort, j.nv, kInf, "effort"));
  velocity_ = append(velocity_, fill(limits.velocity, j.nv, kInf, "velocity"));

  nq_ += j.nq;
  nv_ += j.nv;
  joints_.push_back(j);
  const JointIndex id = joints_.size() - 1;
  Frame f;
  f.name = name;
  f.type = FrameType::Joint;
  f.parent_joint = id;
  f.parent_frame = parent_frame;
  frames_.push_back(f);
  return id;
}

void Model::append_body(JointIndex joint, const Inertia<double>& Y, const SE3<double>& placement) {
  if (joint >= joints_.size()) throw ModelError("append_body: joint index out of range");
  if (!std::isfinite(Y.m) || !Y.h.allFinite() || !Y.I.allFinite())
    throw ModelError("append_body on joint '" + joints_[joint].name + "': non-finite inertia");
  if (Y.m < 0)
    throw ModelError("append_body on joint '" + joints_[joint].name + "': negative mass");
  joints_[joint].inertia += act_inertia<double>(placement, Y);
}

FrameIndex Model::add_frame(const Frame& frame) {
  if (frame.parent_joint >= joints_.size())
    throw ModelError("add_frame '" + frame.name + "': parent joint index out of range");
  if (frame.parent_frame >= frames_.size())
    throw ModelError("add_frame '" + frame.name + "': parent frame index out of range");
  if (!frame.placement.R.allFinite() || !frame.placement.p.allFinite())
    throw ModelError("add_frame '" + frame.name + "': non-finite placement");
  frames_.push_back(frame);
  return frames_.size() - 1;
}

double Model::total_mass() const {
  double m = 0;
  for (std::size_t i = 1; i < joints_.size(); ++i) m += joints_[i].inertia.m;
  return m;
}

bool Model::has_joint(std::string_view name) const {
  for (const Joint& j : joints_)
    if (j.name == name) return true;
  return false;
}

JointIndex Model::joint_id(std::string_view name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return i;
  std::vector<std::string> names;
  for (const Joint& j : joints_) names.push_back(j.name);
  throw InputError("unknown joint '" + std::string(name) + "' in model '" + name_ +
                   "'; known joints: " + known_list(names));
}

bool Model::has_frame(std::string_view name) const {
  for (const Frame& f : frames_)
    if (f.name == name) return true;
  return false;
}

FrameIndex Model::frame_id(std::string_view name) const {
  for (std::size_t i = 0; i < frames_.size(); ++i)
    if (frames_[i].name == name) return i;
  std::vector<std::string> names;
  for (const Frame& f : frames_) names.push_back(f.name);
  throw InputError("unknown frame '" + std::string(name) + "' in model '" + name_ +
                   "'; known frames: " + known_list(names));
}

FrameIndex Model::frame_id(std::string_view name, FrameType type) const {
  for (std::size_t i = 0; i < frames_.size(); ++i)
    if (frames_[i].name == name && frames_[i].type == type) return i;
  std::vector<std::string> names;
  for (const Frame& f : frames_)
    if (f.type == type) names.push_back(f.name);
  throw InputError("unknown " + std::string(to_string(type)) + " frame '" + std::string(name) +
                   "' in model '" + name_ + "'; known " + to_string(type) +
                   " frames: " + known_list(names));
}

std::vector<std::string> Model::joint_names() const {
  std::vector<std::string> r;
  for (std::size_t i = 1; i < joints_.size(); ++i) r.push_back(joints_[i].name);
  return r;
}

std::vector<std::string> Model::q_names() const {
  std::vector<std::string> r;
  for (std::size_t i = 1; i < joints_.size(); ++i) {
    const Joint& j = joints_[i];
    if (j.nq == 1)
      r.push_back(j.name);
    else
      for (int k = 0; k < j.nq; ++k) r.push_back(j.name + "[" + std::to_string(k) + "]");
  }
  return r;
}

std::vector<std::string> Model::v_names() const {
  std::vector<std::string> r;
  for (std::size_t i = 1; i < joints_.size(); ++i) {
    const Joint& j = joints_[i];
    if (j.nv == 1)
      r.push_back(j.name);
    else
      for (int k = 0; k < j.nv; ++k) r.push_back(j.name + "[" + std::to_string(k) + "]");
  }
  return r;
}

std::vector<JointIndex> Model::support(JointIndex i) const {
  std::vector<JointIndex> r;
  for (JointIndex j = i; j > 0; j = joints_.at(j).parent) r.insert(r.begin(), j);
  return r;
}

std::string Model::describe() const {
  std::ostringstream os;
  os << "model '" << name_ << "': nq " << nq_ << ", nv " << nv_ << ", " << joints_.size() - 1
     << " joints, " << frames_.size() << " frames, total mass " << total_mass() << "\n";
  for (std::size_t i = 1; i < joints_.size(); ++i) {
    const Joint& j = joints_[i];
    os << "  joint " << i << " '" << j.name << "' " << to_string(j.type) << " parent '"
       << joints_[j.parent].name << "' q[" << j.idx_q << ":" << j.idx_q + j.nq << "] v[" << j.idx_v
       << ":" << j.idx_v + j.nv << "] mass " << j.inertia.m << "\n";
  }
  for (std::size_t k = 0; k < frames_.size(); ++k) {
    const Frame& f = frames_[k];
    os << "  frame " << k << " '" << f.name << "' " << to_string(f.type) << " on joint '"
       << joints_[f.parent_joint].name << "'\n";
  }
  return os.str();
}

void check_sizes(const Model& model, Eigen::Index q_size, Eigen::Index v_size, Eigen::Index a_size,
                 const char* where) {
  auto bad = [&](const char* what, Eigen::Index got, int expected) {
    throw InputError(std::string(where) + ": " + what + " has size " + std::to_string(got) +
                     ", model '" + model.name() + "' expects " + std::to_string(expected));
  };
  if (q_size >= 0 && q_size != model.nq()) bad("q", q_size, model.nq());
  if (v_size >= 0 && v_size != model.nv()) bad("v", v_size, model.nv());
  if (a_size >= 0 && a_size != model.nv()) bad("a", a_size, model.nv());
}

namespace detail {
void throw_non_finite(const char* where, const char* what) {
  throw InputError(std::string(where) + ": " + what + " has a non-finite entry");
}
}  // namespace detail

// ---------------------------------------------------------------------------------------------
// Configuration helpers (double only).

Eigen::VectorXd neutral(const Model& model) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  for (const Joint& j : model.joints()) {
    if (j.type == JointType::FreeFlyer) q[j.idx_q + 6] = 1.0;
    if (j.type == JointType::RevoluteUnbounded) q[j.idx_q] = 1.0;
  }
  return q;
}

Eigen::VectorXd random_configuration(const Model& model, const Eigen::VectorXd& lower,
                                     const Eigen::VectorXd& upper, std::mt19937& rng) {
  check_sizes(model, lower.size(), -1, -1, "random_configuration (lower)");
  check_sizes(model, upper.size(), -1, -1, "random_configuration (upper)");
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  auto bounded = [](double b, double dflt) {
    return (std::isfinite(b) && std::abs(b) <= 1e10) ? b : dflt;
  };
  Eigen::VectorXd q(model.nq());
  for (std::size_t i = 1; i < model.njoints(); ++i) {
    const Joint& j = model.joint(i);
    const int nvec =
        j.type == JointType::FreeFlyer ? 3 : (j.type == JointType::RevoluteUnbounded ? 0 : j.nq);
    for (int k = 0; k < nvec; ++k) {
      const double lo = bounded(lower[j.idx_q + k], -1.0), hi = bounded(upper[j.idx_q + k], 1.0);
      if (hi < lo)
        throw InputError("random_configuration: lower bound above upper bound for joint '" +
                         j.name + "'");
      q[j.idx_q + k] = lo + (hi - lo) * unit(rng);
    }
    if (j.type == JointType::FreeFlyer) {
      Eigen::Vector4d c;
      do {
        for (int k = 0; k < 4; ++k) c[k] = gauss(rng);
      } while (c.norm() < 1e-6);
      c.normalize();
      q.segment<4>(j.idx_q + 3) = c;
    } else if (j.type == JointType::RevoluteUnbounded) {
      const double th = -M_PI + 2 * M_PI * unit(rng);
      q[j.idx_q] = std::cos(th);
      q[j.idx_q + 1] = std::sin(th);
    }
  }
  return q;
}

Eigen::VectorXd random_configuration(const Model& model, std::mt19937& rng) {
  return random_configuration(model, model.lower_position_limit(), model.upper_position_limit(),
                              rng);
}

Eigen::VectorXd normalize(const Model& model, const Eigen::VectorXd& q) {
  check_sizes(model, q.size(), -1, -1, "normalize");
  Eigen::VectorXd r = q;
  for (const Joint& j : model.joints()) {
    if (j.type == JointType::FreeFlyer) r.segment<4>(j.idx_q + 3).normalize();
    if (j.type == JointType::RevoluteUnbounded) r.segment<2>(j.idx_q).normalize();
  }
  return r;
}

}  // namespace belay::rbd
