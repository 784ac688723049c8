// belay::rbd algorithms — templated on the scalar (double or belay::sym::Expr).
//
// All functions follow Pinocchio's semantics and naming (snake_case):
//   forward_kinematics(model, data, q [, v [, a]])  data.liMi, oMi [, v [, a]]
//   update_frame_placements(model, data)            data.oMf (after forward_kinematics)
//   frame_placement(model, data, frame)             one frame (after forward_kinematics)
//   compute_joint_jacobians(model, data, q)         data.J (WORLD), also oMi
//   get_frame_jacobian(model, data, frame, rf, J)   after compute_joint_jacobians
//   compute_frame_jacobian(model, data, q, frame, rf, J)  all in one
//   get_frame_velocity / get_frame_acceleration / get_frame_classical_acceleration
//                                                   after forward_kinematics(q, v, a)
//   rnea(model, data, q, v, a)                      tau = M(q) a + h(q, v), gravity included
//   nonlinear_effects(model, data, q, v)            h(q, v) = rnea(q, v, 0)
//   generalized_gravity(model, data, q)             g(q)    = rnea(q, 0, 0)
//   crba(model, data, q)                            M(q), full symmetric (Pinocchio fills
//                                                   only the upper triangle)
//   center_of_mass(model, data, q)                  data.com, data.mass
//   jacobian_center_of_mass(model, data, q)         data.Jcom (3 x nv), data.com
//   kinetic_energy(model, data, q, v), potential_energy(model, data, q)
//
// Velocities and accelerations of joints are spatial motions in the joint's
// local frame. For the free-flyer, v[0:3] / v[3:6] are the linear / angular
// velocity of the base in the base frame, and a is the time derivative of
// that local 6-vector (what RNEA expects).
//
// The code never branches on scalar values (only on the model's structure),
// calls math through `using std::sin; sin(x)` and keeps every model constant
// already cast in Data, so the same code traces into sym::Expr exactly.
// Inputs are checked for size (InputError); for floating-point scalars also
// for non-finite entries.
#pragma once

#include <cmath>
#include <type_traits>

#include "belay/rbd/data.hpp"
#include "belay/rbd/model.hpp"
#include "belay/rbd/spatial.hpp"

namespace belay::rbd {

namespace detail {

void throw_non_finite(const char* where, const char* what);

template <typename Derived>
inline void check_finite(const Eigen::MatrixBase<Derived>& x, const char* where, const char* what) {
  if constexpr (std::is_floating_point_v<typename Derived::Scalar>) {
    if (!x.allFinite()) throw_non_finite(where, what);
  }
}

// Rotation about a unit axis by the angle with cosine c and sine s.
template <typename S>
inline Matrix3<S> axis_rotation(AxisKind kind, const Vector3<S>& u, const S& c, const S& s) {
  Matrix3<S> R;
  switch (kind) {
    case AxisKind::X:
      R << S(1), S(0), S(0), S(0), c, -s, S(0), s, c;
      break;
    case AxisKind::Y:
      R << c, S(0), s, S(0), S(1), S(0), -s, S(0), c;
      break;
    case AxisKind::Z:
      R << c, -s, S(0), s, c, S(0), S(0), S(0), S(1);
      break;
    case AxisKind::Unaligned: {
      const S& x = u[0];
      const S& y = u[1];
      const S& z = u[2];
      const S omc = S(1) - c;
      const S xs = x * s, ys = y * s, zs = z * s;
      const S xc = x * omc, yc = y * omc, zc = z * omc;
      const S xyc = x * yc, xzc = x * zc, yzc = y * zc;
      R << c + x * xc, xyc - zs, xzc + ys,  //
          xyc + zs, c + y * yc, yzc - xs,   //
          xzc - ys, yzc + xs, c + z * zc;
      break;
    }
  }
  return R;
}

// axis * s
template <typename S>
inline Vector3<S> axis_scale(AxisKind kind, const Vector3<S>& u, const S& s) {
  switch (kind) {
    case AxisKind::X:
      return Vector3<S>(s, S(0), S(0));
    case AxisKind::Y:
      return Vector3<S>(S(0), s, S(0));
    case AxisKind::Z:
      return Vector3<S>(S(0), S(0), s);
    case AxisKind::Unaligned:
      break;
  }
  return Vector3<S>(u[0] * s, u[1] * s, u[2] * s);
}

// axis . x
template <typename S>
inline S axis_dot(AxisKind kind, const Vector3<S>& u, const Vector3<S>& x) {
  switch (kind) {
    case AxisKind::X:
      return x[0];
    case AxisKind::Y:
      return x[1];
    case AxisKind::Z:
      return x[2];
    case AxisKind::Unaligned:
      break;
  }
  return u[0] * x[0] + u[1] * x[1] + u[2] * x[2];
}

// data.liMi[i] = placement_i * M_joint(q).
template <typename S, typename DQ>
inline void joint_calc(const Joint& jt, Data<S>& data, JointIndex i,
                       const Eigen::MatrixBase<DQ>& q) {
  using std::cos;
  using std::sin;
  const SE3<S>& P = data.joint_placement[i];
  SE3<S>& X = data.liMi[i];
  const int iq = jt.idx_q;
  switch (jt.type) {
    case JointType::FreeFlyer: {
      const Vector3<S> t(q[iq], q[iq + 1], q[iq + 2]);
      const Matrix3<S> Rq = quat_to_matrix<S>(q[iq + 3], q[iq + 4], q[iq + 5], q[iq + 6]);
      if (jt.placement_rotation_identity) {
        X.R = Rq;
        X.p = t + P.p;
      } else {
        X.R = P.R * Rq;
        X.p = P.R * t + P.p;
      }
      break;
    }
    case JointType::Revolute: {
      const S c = cos(S(q[iq])), s = sin(S(q[iq]));
      if (jt.placement_rotation_identity)
        X.R = axis_rotation<S>(jt.axis_kind, data.axis[i], c, s);
      else
        X.R = P.R * axis_rotation<S>(jt.axis_kind, data.axis[i], c, s);
      X.p = P.p;
      break;
    }
    case JointType::RevoluteUnbounded: {
      if (jt.placement_rotation_identity)
        X.R = axis_rotation<S>(jt.axis_kind, data.axis[i], S(q[iq]), S(q[iq + 1]));
      else
        X.R = P.R * axis_rotation<S>(jt.axis_kind, data.axis[i], S(q[iq]), S(q[iq + 1]));
      X.p = P.p;
      break;
    }
    case JointType::Prismatic: {
      X.R = P.R;
      if (jt.placement_rotation_identity)
        X.p = P.p + axis_scale<S>(jt.axis_kind, data.axis[i], S(q[iq]));
      else
        X.p = P.p + P.R * axis_scale<S>(jt.axis_kind, data.axis[i], S(q[iq]));
      break;
    }
    case JointType::Universe:
      X = SE3<S>();
      break;
  }
}

// S_i * x_i (the joint's velocity-segment of x mapped to a local motion).
template <typename S, typename DV>
inline Motion<S> joint_motion(const Joint& jt, const Vector3<S>& u,
                              const Eigen::MatrixBase<DV>& x) {
  const int iv = jt.idx_v;
  switch (jt.type) {
    case JointType::FreeFlyer: {
      Motion<S> m;
      for (int k = 0; k < 6; ++k) m[k] = x[iv + k];
      return m;
    }
    case JointType::Revolute:
    case JointType::RevoluteUnbounded:
      return stack<S>(Vector3<S>::Zero(), axis_scale<S>(jt.axis_kind, u, S(x[iv])));
    case JointType::Prismatic:
      return stack<S>(axis_scale<S>(jt.axis_kind, u, S(x[iv])), Vector3<S>::Zero());
    case JointType::Universe:
      break;
  }
  return Motion<S>::Zero();
}

// Column k of the joint's motion subspace S_i (local frame).
template <typename S>
inline Motion<S> joint_subspace_column(const Joint& jt, const Vector3<S>& u, int k) {
  switch (jt.type) {
    case JointType::FreeFlyer: {
      Motion<S> m = Motion<S>::Zero();
      m[k] = S(1);
      return m;
    }
    case JointType::Revolute:
    case JointType::RevoluteUnbounded:
      return stack<S>(Vector3<S>::Zero(), axis_scale<S>(jt.axis_kind, u, S(1)));
    case JointType::Prismatic:
      return stack<S>(axis_scale<S>(jt.axis_kind, u, S(1)), Vector3<S>::Zero());
    case JointType::Universe:
      break;
  }
  return Motion<S>::Zero();
}

// out.segment(idx_v, nv) = S_i^T f.
template <typename S, typename DOut>
inline void joint_project(const Joint& jt, const Vector3<S>& u, const Force<S>& f, DOut&& out,
                          Eigen::Index row) {
  switch (jt.type) {
    case JointType::FreeFlyer:
      for (int k = 0; k < 6; ++k) out(row + k) = f[k];
      break;
    case JointType::Revolute:
    case JointType::RevoluteUnbounded:
      out(row) = axis_dot<S>(jt.axis_kind, u, ang(f));
      break;
    case JointType::Prismatic:
      out(row) = axis_dot<S>(jt.axis_kind, u, lin(f));
      break;
    case JointType::Universe:
      break;
  }
}

// Row k of S_i^T applied to f.
template <typename S>
inline S joint_project_row(const Joint& jt, const Vector3<S>& u, const Force<S>& f, int k) {
  switch (jt.type) {
    case JointType::FreeFlyer:
      return f[k];
    case JointType::Revolute:
    case JointType::RevoluteUnbounded:
      return axis_dot<S>(jt.axis_kind, u, ang(f));
    case JointType::Prismatic:
      return axis_dot<S>(jt.axis_kind, u, lin(f));
    case JointType::Universe:
      break;
  }
  return S(0);
}

// liMi actions, skipping the rotation for pure-translation joints.
template <typename S>
inline Motion<S> li_act_inv_motion(const Joint& jt, const SE3<S>& X, const Motion<S>& m) {
  return jt.pure_translation() ? translate_inv_motion<S>(X.p, m) : X.act_inv_motion(m);
}
template <typename S>
inline Force<S> li_act_force(const Joint& jt, const SE3<S>& X, const Force<S>& f) {
  return jt.pure_translation() ? translate_force<S>(X.p, f) : X.act_force(f);
}
template <typename S>
inline Inertia<S> li_act_inertia(const Joint& jt, const SE3<S>& X, const Inertia<S>& Y) {
  return jt.pure_translation() ? translate_inertia<S>(X.p, Y) : act_inertia<S>(X, Y);
}

// oMi[parent] * liMi, skipping the rotation product for pure-translation joints.
template <typename S>
inline SE3<S> li_compose(const Joint& jt, const SE3<S>& oMp, const SE3<S>& X) {
  if (jt.pure_translation()) return SE3<S>(oMp.R, oMp.R * X.p + oMp.p);
  return oMp * X;
}

// RNEA core; UseV / UseA: whether v / a are non-zero.
template <bool UseV, bool UseA, typename S, typename DQ, typename DV, typename DA, typename DOut>
inline void rnea_impl(const Model& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q,
                      const Eigen::MatrixBase<DV>& v, const Eigen::MatrixBase<DA>& a, DOut& tau) {
  const auto& joints = model.joints();
  const std::size_t nj = joints.size();
  data.v[0].setZero();
  data.a_gf[0] = data.minus_gravity;
  for (std::size_t i = 1; i < nj; ++i) {
    const Joint& jt = joints[i];
    const JointIndex parent = jt.parent;
    joint_calc(jt, data, i, q);
    const SE3<S>& X = data.liMi[i];
    const Inertia<S>& Y = data.inertia[i];
    data.a_gf[i] = li_act_inv_motion<S>(jt, X, data.a_gf[parent]);
    if constexpr (UseA) data.a_gf[i] += joint_motion<S>(jt, data.axis[i], a);
    if constexpr (UseV) {
      const Motion<S> vj = joint_motion<S>(jt, data.axis[i], v);
      data.v[i] = vj;
      if (parent > 0) data.v[i] += li_act_inv_motion<S>(jt, X, data.v[parent]);
      data.a_gf[i] += cross_motion<S>(data.v[i], vj);
      data.f[i] = Y * data.a_gf[i] + cross_force<S>(data.v[i], Y * data.v[i]);
    } else {
      data.v[i].setZero();
      data.f[i] = Y * data.a_gf[i];
    }
  }
  for (std::size_t i = nj - 1; i > 0; --i) {
    const Joint& jt = joints[i];
    joint_project<S>(jt, data.axis[i], data.f[i], tau, jt.idx_v);
    if (jt.parent > 0) data.f[jt.parent] += li_act_force<S>(jt, data.liMi[i], data.f[i]);
  }
}

template <typename S>
inline SE3<S> frame_in_world(const Model& model, const Data<S>& data, FrameIndex fid) {
  const Frame& fr = model.frames()[fid];
  return data.oMi[fr.parent_joint] * data.frame_placement[fid];
}

inline void check_frame(const Model& model, FrameIndex fid, const char* where) {
  if (fid >= model.nframes()) {
    throw InputError(std::string(where) + ": frame index " + std::to_string(fid) +
                     " out of range (model has " + std::to_string(model.nframes()) + " frames)");
  }
}

// A world-frame (WORLD convention) Jacobian column converted to rf at frame oMf.
template <typename S>
inline Motion<S> convert_world_column(const Motion<S>& c, const SE3<S>& oMf, ReferenceFrame rf) {
  switch (rf) {
    case ReferenceFrame::World:
      return c;
    case ReferenceFrame::LocalWorldAligned:
      return stack<S>(lin(c) - cross<S>(oMf.p, ang(c)), ang(c));
    case ReferenceFrame::Local:
      break;
  }
  return oMf.act_inv_motion(c);
}

}  // namespace detail

// ---------------------------------------------------------------------------------------------
// Kinematics

template <typename S, typename DQ>
void forward_kinematics(const Model& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q) {
  check_sizes(model, q.size(), -1, -1, "forward_kinematics");
  detail::check_finite(q, "forward_kinematics", "q");
  const auto& joints = model.joints();
  data.oMi[0] = SE3<S>();
  for (std::size_t i = 1; i < joints.size(); ++i) {
    const Joint& jt = joints[i];
    detail::joint_calc(jt, data, i, q);
    data.oMi[i] =
        jt.parent > 0 ? detail::li_compose<S>(jt, data.oMi[jt.parent], data.liMi[i]) : data.liMi[i];
  }
}

template <typename S, typename DQ, typename DV>
void forward_kinematics(const Model& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q,
                        const Eigen::MatrixBase<DV>& v) {
  check_sizes(model, q.size(), v.size(), -1, "forward_kinematics");
  detail::check_finite(q, "forward_kinematics", "q");
  detail::check_finite(v, "forward_kinematics", "v");
  const auto& joints = model.joints();
  data.oMi[0] = SE3<S>();
  data.v[0].setZero();
  for (std::size_t i = 1; i < joints.size(); ++i) {
    const Joint& jt = joints[i];
    const JointIndex parent = jt.parent;
    detail::joint_calc(jt, data, i, q);
    const SE3<S>& X = data.liMi[i];
    data.oMi[i] = parent > 0 ? detail::li_compose<S>(jt, data.oMi[parent], X) : X;
    data.v[i] = detail::joint_motion<S>(jt, data.axis[i], v);
    if (parent > 0) data.v[i] += detail::li_act_inv_motion<S>(jt, X, data.v[parent]);
  }
}

template <typename S, typename DQ, typename DV, typename DA>
void forward_kinematics(const Model& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q,
                        const Eigen::MatrixBase<DV>& v, const Eigen::MatrixBase<DA>& a) {
  check_sizes(model, q.size(), v.size(), a.size(), "forward_kinematics");
  detail::check_finite(q, "forward_kinematics", "q");
  detail::check_finite(v, "forward_kinematics", "v");
  detail::check_finite(a, "forward_kinematics", "a");
  const auto& joints = model.joints();
  data.oMi[0] = SE3<S>();
  data.v[0].setZero();
  data.a[0].setZero();
  for (std::size_t i = 1; i < joints.size(); ++i) {
    const Joint& jt = joints[i];
    const JointIndex parent = jt.parent;
    detail::joint_calc(jt, data, i, q);
    const SE3<S>& X = data.liMi[i];
    data.oMi[i] = parent > 0 ? detail::li_compose<S>(jt, data.oMi[parent], X) : X;
    const Motion<S> vj = detail::joint_motion<S>(jt, data.axis[i], v);
    data.v[i] = vj;
    data.a[i] = detail::joint_motion<S>(jt, data.axis[i], a);
    if (parent > 0) {
      data.v[i] += detail::li_act_inv_motion<S>(jt, X, data.v[parent]);
      data.a[i] += detail::li_act_inv_motion<S>(jt, X, data.a[parent]);
    }
    data.a[i] += cross_motion<S>(data.v[i], vj);
  }
}

// data.oMf for every frame (after forward_kinematics).
template <typename S>
void update_frame_placements(const Model& model, Data<S>& data) {
  for (FrameIndex k = 0; k < model.nframes(); ++k)
    data.oMf[k] = detail::frame_in_world(model, data, k);
}

// Placement of one frame in the world (after forward_kinematics); also stored in data.oMf.
template <typename S>
const SE3<S>& frame_placement(const Model& model, Data<S>& data, FrameIndex fid) {
  detail::check_frame(model, fid, "frame_placement");
  data.oMf[fid] = detail::frame_in_world(model, data, fid);
  return data.oMf[fid];
}

// Forward kinematics and the WORLD Jacobian of every joint: data.J (6 x nv).
template <typename S, typename DQ>
const Matrix6X<S>& compute_joint_jacobians(const Model& model, Data<S>& data,
                                           const Eigen::MatrixBase<DQ>& q) {
  forward_kinematics(model, data, q);
  const auto& joints = model.joints();
  for (std::size_t i = 1; i < joints.size(); ++i) {
    const Joint& jt = joints[i];
    for (int k = 0; k < jt.nv; ++k)
      data.J.col(jt.idx_v + k) =
          data.oMi[i].act_motion(detail::joint_subspace_column<S>(jt, data.axis[i], k));
  }
  return data.J;
}

// Jacobian of a frame in the reference frame rf (after compute_joint_jacobians);
// J is resized to 6 x nv; columns of joints not supporting the frame are zero.
template <typename S>
void get_frame_jacobian(const Model& model, const Data<S>& data, FrameIndex fid, ReferenceFrame rf,
                        Matrix6X<S>& J) {
  detail::check_frame(model, fid, "get_frame_jacobian");
  if (J.cols() != model.nv()) J.resize(6, model.nv());
  J.setZero();
  const SE3<S> oMf = detail::frame_in_world(model, data, fid);
  const auto& joints = model.joints();
  for (JointIndex j = model.frames()[fid].parent_joint; j > 0; j = joints[j].parent) {
    const Joint& jt = joints[j];
    for (int k = 0; k < jt.nv; ++k)
      J.col(jt.idx_v + k) = detail::convert_world_column<S>(data.J.col(jt.idx_v + k), oMf, rf);
  }
}

template <typename S>
Matrix6X<S> get_frame_jacobian(const Model& model, const Data<S>& data, FrameIndex fid,
                               ReferenceFrame rf) {
  Matrix6X<S> J(6, model.nv());
  get_frame_jacobian(model, data, fid, rf, J);
  return J;
}

// Forward kinematics and one frame Jacobian (only the supporting joints' columns
// are computed; data.J is not touched). J is resized to 6 x nv.
template <typename S, typename DQ>
void compute_frame_jacobian(const Model& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q,
                            FrameIndex fid, ReferenceFrame rf, Matrix6X<S>& J) {
  detail::check_frame(model, fid, "compute_frame_jacobian");
  forward_kinematics(model, data, q);
  if (J.cols() != model.nv()) J.resize(6, model.nv());
  J.setZero();
  const SE3<S> oMf = detail::frame_in_world(model, data, fid);
  data.oMf[fid] = oMf;
  const auto& joints = model.joints();
  for (JointIndex j = model.frames()[fid].parent_joint; j > 0; j = joints[j].parent) {
    const Joint& jt = joints[j];
    if (rf == ReferenceFrame::Local) {
      const SE3<S> fMj = oMf.act_inv(data.oMi[j]);
      for (int k = 0; k < jt.nv; ++k)
        J.col(jt.idx_v + k) = fMj.act_motion(detail::joint_subspace_column<S>(jt, data.axis[j], k));
    } else {
      for (int k = 0; k < jt.nv; ++k)
        J.col(jt.idx_v + k) = detail::convert_world_column<S>(
            data.oMi[j].act_motion(detail::joint_subspace_column<S>(jt, data.axis[j], k)), oMf, rf);
    }
  }
}

template <typename S, typename DQ>
Matrix6X<S> compute_frame_jacobian(const Model& model, Data<S>& data,
                                   const Eigen::MatrixBase<DQ>& q, FrameIndex fid,
                                   ReferenceFrame rf) {
  Matrix6X<S> J(6, model.nv());
  compute_frame_jacobian(model, data, q, fid, rf, J);
  return J;
}

namespace detail {
template <typename S>
inline Motion<S> express_frame_motion(const Model& model, const Data<S>& data, FrameIndex fid,
                                      ReferenceFrame rf, const Motion<S>& m_joint) {
  const Frame& fr = model.frames()[fid];
  switch (rf) {
    case ReferenceFrame::World:
      return data.oMi[fr.parent_joint].act_motion(m_joint);
    case ReferenceFrame::LocalWorldAligned: {
      const Motion<S> ml = data.frame_placement[fid].act_inv_motion(m_joint);
      const Matrix3<S> R = data.oMi[fr.parent_joint].R * data.frame_placement[fid].R;
      return stack<S>(R * lin(ml), R * ang(ml));
    }
    case ReferenceFrame::Local:
      break;
  }
  return data.frame_placement[fid].act_inv_motion(m_joint);
}
}  // namespace detail

// Spatial velocity of a frame in rf (after forward_kinematics(q, v)).
template <typename S>
Motion<S> get_frame_velocity(const Model& model, const Data<S>& data, FrameIndex fid,
                             ReferenceFrame rf) {
  detail::check_frame(model, fid, "get_frame_velocity");
  return detail::express_frame_motion(model, data, fid, rf,
                                      data.v[model.frames()[fid].parent_joint]);
}

// Spatial acceleration of a frame in rf (after forward_kinematics(q, v, a)).
template <typename S>
Motion<S> get_frame_acceleration(const Model& model, const Data<S>& data, FrameIndex fid,
                                 ReferenceFrame rf) {
  detail::check_frame(model, fid, "get_frame_acceleration");
  return detail::express_frame_motion(model, data, fid, rf,
                                      data.a[model.frames()[fid].parent_joint]);
}

// Classical acceleration (Pinocchio getFrameClassicalAcceleration): the spatial
// acceleration plus w x v on the linear part, both in rf. In LOCAL_WORLD_ALIGNED
// the linear part is the second time derivative of the frame origin's world position.
template <typename S>
Motion<S> get_frame_classical_acceleration(const Model& model, const Data<S>& data, FrameIndex fid,
                                           ReferenceFrame rf) {
  const Motion<S> vel = get_frame_velocity(model, data, fid, rf);
  Motion<S> acc = get_frame_acceleration(model, data, fid, rf);
  acc.template head<3>() += cross<S>(ang(vel), lin(vel));
  return acc;
}

// ---------------------------------------------------------------------------------------------
// Dynamics

// Inverse dynamics with gravity: tau = M(q) a + h(q, v). Result in data.tau.
// (Computes data.liMi, v, a_gf, f; not oMi.)
template <typename S, typename DQ, typename DV, typename DA>
const VectorX<S>& rnea(const Model& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q,
                       const Eigen::MatrixBase<DV>& v, const Eigen::MatrixBase<DA>& a) {
  check_sizes(model, q.size(), v.size(), a.size(), "rnea");
  detail::check_finite(q, "rnea", "q");
  detail::check_finite(v, "rnea", "v");
  detail::check_finite(a, "rnea", "a");
  detail::rnea_impl<true, true>(model, data, q, v, a, data.tau);
  return data.tau;
}

// h(q, v) = rnea(q, v, 0). Result in data.nle.
template <typename S, typename DQ, typename DV>
const VectorX<S>& nonlinear_effects(const Model& model, Data<S>& data,
                                    const Eigen::MatrixBase<DQ>& q,
                                    const Eigen::MatrixBase<DV>& v) {
  check_sizes(model, q.size(), v.size(), -1, "nonlinear_effects");
  detail::check_finite(q, "nonlinear_effects", "q");
  detail::check_finite(v, "nonlinear_effects", "v");
  detail::rnea_impl<true, false>(model, data, q, v, v, data.nle);
  return data.nle;
}

// g(q) = rnea(q, 0, 0). Result in data.g.
template <typename S, typename DQ>
const VectorX<S>& generalized_gravity(const Model& model, Data<S>& data,
                                      const Eigen::MatrixBase<DQ>& q) {
  check_sizes(model, q.size(), -1, -1, "generalized_gravity");
  detail::check_finite(q, "generalized_gravity", "q");
  detail::rnea_impl<false, false>(model, data, q, q, q, data.g);
  return data.g;
}

// Joint-space inertia matrix M(q), full symmetric, in data.M (composite rigid bodies).
template <typename S, typename DQ>
const MatrixX<S>& crba(const Model& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q) {
  check_sizes(model, q.size(), -1, -1, "crba");
  detail::check_finite(q, "crba", "q");
  const auto& joints = model.joints();
  const std::size_t nj = joints.size();
  for (std::size_t i = 1; i < nj; ++i) {
    detail::joint_calc(joints[i], data, i, q);
    data.Ycrb[i] = data.inertia[i];
  }
  data.M.setZero();
  for (std::size_t i = nj - 1; i > 0; --i) {
    const Joint& jt = joints[i];
    const Inertia<S>& Yc = data.Ycrb[i];
    for (int k = 0; k < jt.nv; ++k) {
      const Eigen::Index col = jt.idx_v + k;
      Force<S> f = Yc * detail::joint_subspace_column<S>(jt, data.axis[i], k);
      for (int r = 0; r < jt.nv; ++r)
        data.M(jt.idx_v + r, col) = detail::joint_project_row<S>(jt, data.axis[i], f, r);
      for (JointIndex j = i; joints[j].parent > 0; j = joints[j].parent) {
        f = detail::li_act_force<S>(joints[j], data.liMi[j], f);
        const JointIndex p = joints[j].parent;
        const Joint& jp = joints[p];
        for (int r = 0; r < jp.nv; ++r) {
          const S val = detail::joint_project_row<S>(jp, data.axis[p], f, r);
          data.M(jp.idx_v + r, col) = val;
          data.M(col, jp.idx_v + r) = val;
        }
      }
    }
    if (jt.parent > 0)
      data.Ycrb[jt.parent] += detail::li_act_inertia<S>(jt, data.liMi[i], data.Ycrb[i]);
  }
  return data.M;
}

// ---------------------------------------------------------------------------------------------
// Centre of mass and energy

// Whole-body centre of mass in the world (data.com) and mass (data.mass); also oMi.
template <typename S, typename DQ>
const Vector3<S>& center_of_mass(const Model& model, Data<S>& data,
                                 const Eigen::MatrixBase<DQ>& q) {
  forward_kinematics(model, data, q);
  S mass = S(0);
  Vector3<S> mc = Vector3<S>::Zero();
  for (std::size_t i = 1; i < model.njoints(); ++i) {
    const Inertia<S>& Y = data.inertia[i];
    mass += Y.m;
    mc += data.oMi[i].R * Y.h + Y.m * data.oMi[i].p;
  }
  data.mass = mass;
  data.com = mc / mass;
  return data.com;
}

// Jacobian of the centre of mass (world axes, 3 x nv) in data.Jcom; also data.com
// and data.mass (data.f is used as scratch).
template <typename S, typename DQ>
const Eigen::Matrix<S, 3, Eigen::Dynamic>& jacobian_center_of_mass(const Model& model,
                                                                   Data<S>& data,
                                                                   const Eigen::MatrixBase<DQ>& q) {
  forward_kinematics(model, data, q);
  const auto& joints = model.joints();
  const std::size_t nj = joints.size();
  // Subtree mass and first moment (world), accumulated leaves to root in data.f (linear: m c,
  // angular[0]: m).
  std::vector<Force<S>>& acc = data.f;
  for (std::size_t i = 0; i < nj; ++i) acc[i].setZero();
  for (std::size_t i = 1; i < nj; ++i) {
    const Inertia<S>& Y = data.inertia[i];
    acc[i].template head<3>() = data.oMi[i].R * Y.h + Y.m * data.oMi[i].p;
    acc[i][3] = Y.m;
  }
  for (std::size_t i = nj - 1; i > 0; --i) {
    if (joints[i].parent > 0) acc[joints[i].parent] += acc[i];
  }
  S mass = S(0);
  Vector3<S> mc = Vector3<S>::Zero();
  for (std::size_t i = 1; i < nj; ++i) {
    if (joints[i].parent == 0) {
      mass += acc[i][3];
      mc += acc[i].template head<3>();
    }
  }
  const S inv_mass = S(1) / mass;
  for (std::size_t i = 1; i < nj; ++i) {
    const Joint& jt = joints[i];
    const Vector3<S> mci = acc[i].template head<3>();
    const S mi = acc[i][3];
    for (int k = 0; k < jt.nv; ++k) {
      const Motion<S> c =
          data.oMi[i].act_motion(detail::joint_subspace_column<S>(jt, data.axis[i], k));
      data.Jcom.col(jt.idx_v + k) = (mi * lin(c) + cross<S>(ang(c), mci)) * inv_mass;
    }
  }
  data.mass = mass;
  data.com = mc * inv_mass;
  return data.Jcom;
}

// Kinetic energy 1/2 v^T M(q) v (data.kinetic_energy); runs forward_kinematics(q, v).
template <typename S, typename DQ, typename DV>
S kinetic_energy(const Model& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q,
                 const Eigen::MatrixBase<DV>& v) {
  forward_kinematics(model, data, q, v);
  S T = S(0);
  for (std::size_t i = 1; i < model.njoints(); ++i) T += data.inertia[i].vtiv(data.v[i]);
  data.kinetic_energy = S(0.5) * T;
  return data.kinetic_energy;
}

// Potential energy -sum_i m_i g . c_i (data.potential_energy); runs forward_kinematics(q).
template <typename S, typename DQ>
S potential_energy(const Model& model, Data<S>& data, const Eigen::MatrixBase<DQ>& q) {
  forward_kinematics(model, data, q);
  S U = S(0);
  for (std::size_t i = 1; i < model.njoints(); ++i) {
    const Inertia<S>& Y = data.inertia[i];
    U -= data.gravity.dot(data.oMi[i].R * Y.h + Y.m * data.oMi[i].p);
  }
  data.potential_energy = U;
  return U;
}

}  // namespace belay::rbd
