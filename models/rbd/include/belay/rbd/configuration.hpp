// belay::rbd configuration space: the Lie-group operations on q.
//
//   neutral(model)                     identity configuration (quaternion (0,0,0,1), cos/sin (1,0))
//   integrate(model, q, v)             q ⊕ v: free-flyer q * exp6(v) with v in the LOCAL frame
//                                      (Pinocchio's SE(3) integrate), revolute-unbounded
//                                      rotation of (cos, sin), vector joints q + v
//   difference(model, q0, q1)          q1 ⊖ q0 = log6(M0^{-1} M1) etc.,
//                                      so that integrate(q0, difference(q0, q1)) = q1
//   random_configuration(model, rng)   uniform within the position limits (infinite
//                                      bounds replaced by [-1, 1]); uniform rotations
//   normalize(model, q)                quaternions / (cos, sin) pairs to unit length
//
// integrate and difference are templates and branch-free: the small-angle
// Taylor branches are selected with if_else() for symbolic scalars (found by
// argument-dependent lookup) and with ?: for double, and the non-selected
// branch stays finite at zero, so traced derivatives are well defined there.
// The free-flyer quaternion is integrated as q0 ⊗ exp(w/2) followed by
// Pinocchio's sign rule (result . q0 >= 0) and first-order renormalisation
// (q *= (3 - |q|^2) / 2); this equals Pinocchio's rotation-matrix route up to
// rounding. difference() returns the rotation vector of angle in [0, pi].
#pragma once

#include <cmath>
#include <limits>
#include <random>

#include "belay/rbd/algorithms.hpp"
#include "belay/rbd/model.hpp"

namespace belay::rbd {

namespace detail {

inline double select(bool c, double a, double b) {
  return c ? a : b;
}
template <typename S>
inline S select(const S& c, const S& a, const S& b) {
  return if_else(c, a, b);  // ADL: belay::sym::if_else for Expr
}

// Taylor threshold of Pinocchio (TaylorSeriesExpansion<double>::precision<3>()).
inline double taylor_precision() {
  return std::cbrt(std::numeric_limits<double>::epsilon());
}

// Hamilton product, quaternions stored (x, y, z, w).
template <typename S>
inline Eigen::Matrix<S, 4, 1> quat_mul(const Eigen::Matrix<S, 4, 1>& a,
                                       const Eigen::Matrix<S, 4, 1>& b) {
  Eigen::Matrix<S, 4, 1> r;
  r[0] = a[3] * b[0] + b[3] * a[0] + (a[1] * b[2] - a[2] * b[1]);
  r[1] = a[3] * b[1] + b[3] * a[1] + (a[2] * b[0] - a[0] * b[2]);
  r[2] = a[3] * b[2] + b[3] * a[2] + (a[0] * b[1] - a[1] * b[0]);
  r[3] = a[3] * b[3] - (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
  return r;
}

}  // namespace detail

Eigen::VectorXd neutral(const Model& model);

template <typename S, typename DQ, typename DV>
VectorX<S> integrate(const Model& model, const Eigen::MatrixBase<DQ>& q,
                     const Eigen::MatrixBase<DV>& v) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  check_sizes(model, q.size(), v.size(), -1, "integrate");
  detail::check_finite(q, "integrate", "q");
  detail::check_finite(v, "integrate", "v");
  VectorX<S> out(model.nq());
  const double eps = std::numeric_limits<double>::epsilon();
  const S prec(detail::taylor_precision());
  for (std::size_t i = 1; i < model.njoints(); ++i) {
    const Joint& jt = model.joint(i);
    const int iq = jt.idx_q, iv = jt.idx_v;
    switch (jt.type) {
      case JointType::FreeFlyer: {
        const Vector3<S> u(v[iv], v[iv + 1], v[iv + 2]);
        const Vector3<S> w(v[iv + 3], v[iv + 4], v[iv + 5]);
        const S t2 = w.dot(w);
        const S t2s = t2 + S(eps * eps);
        const S t = sqrt(t2s);
        const S st = sin(t), ct = cos(t);
        const auto small = t < prec;
        const S alpha_wxv = detail::select(small, S(0.5) - t2 / S(24), (S(1) - ct) / t2s);
        const S alpha_v = detail::select(small, S(1) - t2 / S(6), st / t);
        const S alpha_w = detail::select(small, S(1) / S(6) - t2 / S(120), (S(1) - st / t) / t2s);
        const Vector3<S> trans =
            alpha_v * u + (alpha_w * w.dot(u)) * w + alpha_wxv * cross<S>(w, u);
        const S x = q[iq + 3], y = q[iq + 4], z = q[iq + 5], qw = q[iq + 6];
        const Matrix3<S> R0 = quat_to_matrix<S>(x, y, z, qw);
        const Vector3<S> p1 = Vector3<S>(q[iq], q[iq + 1], q[iq + 2]) + R0 * trans;
        const S th = S(0.5) * t;
        const S k = detail::select(small, S(0.5) - t2 / S(48), sin(th) / t);
        const S cw = detail::select(small, S(1) - t2 / S(8), cos(th));
        const Eigen::Matrix<S, 4, 1> q0(x, y, z, qw);
        const Eigen::Matrix<S, 4, 1> dq(k * w[0], k * w[1], k * w[2], cw);
        Eigen::Matrix<S, 4, 1> q1 = detail::quat_mul<S>(q0, dq);
        // Pinocchio's sign rule: the result has a non-negative dot product with q0.
        q1 *= detail::select(q1.dot(q0) < S(0), S(-1), S(1));
        const S n2 = q1.dot(q1);
        q1 *= (S(3) - n2) / S(2);
        for (int r = 0; r < 3; ++r) out[iq + r] = p1[r];
        for (int r = 0; r < 4; ++r) out[iq + 3 + r] = q1[r];
        break;
      }
      case JointType::RevoluteUnbounded: {
        const S ca = q[iq], sa = q[iq + 1];
        const S cw = cos(S(v[iv])), sw = sin(S(v[iv]));
        S c1 = cw * ca - sw * sa;
        S s1 = sw * ca + cw * sa;
        const S scale = (S(3) - (c1 * c1 + s1 * s1)) / S(2);
        out[iq] = c1 * scale;
        out[iq + 1] = s1 * scale;
        break;
      }
      case JointType::Revolute:
      case JointType::Prismatic:
        out[iq] = q[iq] + v[iv];
        break;
      case JointType::Universe:
        break;
    }
  }
  return out;
}

template <typename S, typename DQ0, typename DQ1>
VectorX<S> difference(const Model& model, const Eigen::MatrixBase<DQ0>& q0,
                      const Eigen::MatrixBase<DQ1>& q1) {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  check_sizes(model, q0.size(), -1, -1, "difference");
  check_sizes(model, q1.size(), -1, -1, "difference");
  detail::check_finite(q0, "difference", "q0");
  detail::check_finite(q1, "difference", "q1");
  VectorX<S> out(model.nv());
  const double eps = std::numeric_limits<double>::epsilon();
  const S prec(detail::taylor_precision());
  for (std::size_t i = 1; i < model.njoints(); ++i) {
    const Joint& jt = model.joint(i);
    const int iq = jt.idx_q, iv = jt.idx_v;
    switch (jt.type) {
      case JointType::FreeFlyer: {
        const Eigen::Matrix<S, 4, 1> a(-q0[iq + 3], -q0[iq + 4], -q0[iq + 5],
                                       q0[iq + 6]);  // conjugate
        const Eigen::Matrix<S, 4, 1> b(q1[iq + 3], q1[iq + 4], q1[iq + 5], q1[iq + 6]);
        Eigen::Matrix<S, 4, 1> dq = detail::quat_mul<S>(a, b);
        const S sgn = detail::select(dq[3] < S(0), S(-1), S(1));
        dq *= sgn;
        const S n2 = dq[0] * dq[0] + dq[1] * dq[1] + dq[2] * dq[2];
        const S n = sqrt(n2 + S(eps * eps));
        const S cw = dq[3];
        const S theta = S(2) * atan2(n, cw);
        const S cw_safe = detail::select(cw < prec, S(1), cw);
        const S k = detail::select(
            n < prec, S(2) / cw_safe - S(2) * n2 / (S(3) * cw_safe * cw_safe * cw_safe), theta / n);
        const Vector3<S> w(k * dq[0], k * dq[1], k * dq[2]);
        const Matrix3<S> R0 = quat_to_matrix<S>(q0[iq + 3], q0[iq + 4], q0[iq + 5], q0[iq + 6]);
        const Vector3<S> dp(q1[iq] - q0[iq], q1[iq + 1] - q0[iq + 1], q1[iq + 2] - q0[iq + 2]);
        const Vector3<S> p = R0.transpose() * dp;
        const S t2 = w.dot(w);
        const auto small = theta < prec;
        const S st = sin(theta), ct = cos(theta);
        const S omc = detail::select(small, S(1), S(1) - ct);
        const S ts = detail::select(small, S(1), theta);
        const S alpha =
            detail::select(small, S(1) - t2 / S(12) - t2 * t2 / S(720), ts * st / (S(2) * omc));
        const S beta = detail::select(small, S(1) / S(12) + t2 / S(720),
                                      S(1) / (ts * ts) - st / (S(2) * ts * omc));
        const Vector3<S> vl = alpha * p - S(0.5) * cross<S>(w, p) + (beta * w.dot(p)) * w;
        for (int r = 0; r < 3; ++r) out[iv + r] = vl[r];
        for (int r = 0; r < 3; ++r) out[iv + 3 + r] = w[r];
        break;
      }
      case JointType::RevoluteUnbounded: {
        const S c0 = q0[iq], s0 = q0[iq + 1], c1 = q1[iq], s1 = q1[iq + 1];
        out[iv] = atan2(c0 * s1 - s0 * c1, c0 * c1 + s0 * s1);
        break;
      }
      case JointType::Revolute:
      case JointType::Prismatic:
        out[iv] = q1[iq] - q0[iq];
        break;
      case JointType::Universe:
        break;
    }
  }
  return out;
}

// Uniform random configuration within the model's position limits (bounds that
// are infinite or beyond 1e10 in magnitude are replaced by -1 / +1); free-flyer
// rotations uniform on SO(3), unbounded revolute angles uniform on the circle.
Eigen::VectorXd random_configuration(const Model& model, std::mt19937& rng);
// Same, with explicit bounds (size nq; the quaternion / cos-sin entries are ignored).
Eigen::VectorXd random_configuration(const Model& model, const Eigen::VectorXd& lower,
                                     const Eigen::VectorXd& upper, std::mt19937& rng);
// Quaternions and (cos, sin) pairs scaled to unit norm.
Eigen::VectorXd normalize(const Model& model, const Eigen::VectorXd& q);

}  // namespace belay::rbd
