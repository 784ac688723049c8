// belay::rbd spatial algebra — small fixed-size types templated on the scalar.
//
// Conventions (Pinocchio's):
//  * A motion (spatial velocity / acceleration) is a 6-vector [linear; angular].
//  * A force (wrench) is a 6-vector [force; torque].
//  * SE3 {R, p} maps coordinates in frame B to frame A: x_A = R x_B + p
//    (it is "aMb", the placement of B in A).
//  * Inertia {m, h, I}: mass, first moment h = m c (c the centre of mass) and
//    rotational inertia I about the FRAME ORIGIN (not about the CoM). This
//    representation adds bodies without dividing by masses, so zero-mass
//    bodies cost nothing and symbolic tracing stays division-free.
//
// Every function here is branch-free in the scalar values, so it can be
// instantiated with belay::sym::Expr.
#pragma once

#include <Eigen/Core>

namespace belay::rbd {

template <typename S>
using Vector3 = Eigen::Matrix<S, 3, 1>;
template <typename S>
using Matrix3 = Eigen::Matrix<S, 3, 3>;
template <typename S>
using Vector6 = Eigen::Matrix<S, 6, 1>;
template <typename S>
using Motion = Vector6<S>;  // [linear; angular]
template <typename S>
using Force = Vector6<S>;  // [force; torque]
template <typename S>
using VectorX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <typename S>
using MatrixX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <typename S>
using Matrix6X = Eigen::Matrix<S, 6, Eigen::Dynamic>;

// a x b, written out (no reliance on Eigen's vectorised cross for exotic scalars).
template <typename S>
inline Vector3<S> cross(const Vector3<S>& a, const Vector3<S>& b) {
  return Vector3<S>(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                    a[0] * b[1] - a[1] * b[0]);
}

template <typename S>
inline Matrix3<S> skew(const Vector3<S>& a) {
  Matrix3<S> m;
  m << S(0), -a[2], a[1], a[2], S(0), -a[0], -a[1], a[0], S(0);
  return m;
}

// Copies the lower triangle of a 3x3 matrix onto the upper one (exact symmetry).
template <typename S>
inline void symmetrize_from_lower(Matrix3<S>& M) {
  M(0, 1) = M(1, 0);
  M(0, 2) = M(2, 0);
  M(1, 2) = M(2, 1);
}

template <typename S>
inline Vector3<S> lin(const Vector6<S>& m) {
  return m.template head<3>();
}
template <typename S>
inline Vector3<S> ang(const Vector6<S>& m) {
  return m.template tail<3>();
}
template <typename S>
inline Vector6<S> stack(const Vector3<S>& top, const Vector3<S>& bottom) {
  Vector6<S> r;
  r[0] = top[0];
  r[1] = top[1];
  r[2] = top[2];
  r[3] = bottom[0];
  r[4] = bottom[1];
  r[5] = bottom[2];
  return r;
}

// Motion cross motion: v x m = [w x m_l + v_l x m_w; w x m_w].
template <typename S>
inline Motion<S> cross_motion(const Motion<S>& v, const Motion<S>& m) {
  const Vector3<S> vl = lin(v), vw = ang(v), ml = lin(m), mw = ang(m);
  return stack<S>(cross<S>(vw, ml) + cross<S>(vl, mw), cross<S>(vw, mw));
}

// Motion cross force (dual): v x* f = [w x f_l; w x f_w + v_l x f_l].
template <typename S>
inline Force<S> cross_force(const Motion<S>& v, const Force<S>& f) {
  const Vector3<S> vl = lin(v), vw = ang(v), fl = lin(f), fw = ang(f);
  return stack<S>(cross<S>(vw, fl), cross<S>(vw, fw) + cross<S>(vl, fl));
}

// ---------------------------------------------------------------------------------------------
// Rigid transform.
template <typename S>
struct SE3 {
  Matrix3<S> R = Matrix3<S>::Identity();
  Vector3<S> p = Vector3<S>::Zero();

  SE3() = default;
  SE3(const Matrix3<S>& R_, const Vector3<S>& p_) : R(R_), p(p_) {}
  static SE3 Identity() { return SE3(); }

  template <typename T>
  SE3<T> cast() const {
    return SE3<T>(R.template cast<T>(), p.template cast<T>());
  }

  // this * other
  SE3 operator*(const SE3& o) const { return SE3(R * o.R, R * o.p + p); }
  SE3 inverse() const { return SE3(R.transpose(), -(R.transpose() * p)); }
  // this^{-1} * other
  SE3 act_inv(const SE3& o) const { return SE3(R.transpose() * o.R, R.transpose() * (o.p - p)); }

  Vector3<S> act_point(const Vector3<S>& x) const { return R * x + p; }
  Vector3<S> act_inv_point(const Vector3<S>& x) const { return R.transpose() * (x - p); }

  // Motion in B -> motion in A: [R v + p x (R w); R w].
  Motion<S> act_motion(const Motion<S>& m) const {
    const Vector3<S> w = R * ang(m);
    return stack<S>(R * lin(m) + cross<S>(p, w), w);
  }
  // Motion in A -> motion in B.
  Motion<S> act_inv_motion(const Motion<S>& m) const {
    const Vector3<S> mw = ang(m);
    const Vector3<S> l = lin(m) - cross<S>(p, mw);
    return stack<S>(R.transpose() * l, R.transpose() * mw);
  }
  // Force in B -> force in A: [R f; R t + p x (R f)].
  Force<S> act_force(const Force<S>& f) const {
    const Vector3<S> fl = R * lin(f);
    return stack<S>(fl, R * ang(f) + cross<S>(p, fl));
  }
  // Force in A -> force in B.
  Force<S> act_inv_force(const Force<S>& f) const {
    const Vector3<S> fl = lin(f);
    return stack<S>(R.transpose() * fl, R.transpose() * (ang(f) - cross<S>(p, fl)));
  }
  // 6x6 action matrix on motions ([R, [p]R; 0, R]).
  Eigen::Matrix<S, 6, 6> action_matrix() const {
    Eigen::Matrix<S, 6, 6> X;
    X.template topLeftCorner<3, 3>() = R;
    X.template topRightCorner<3, 3>() = skew<S>(p) * R;
    X.template bottomLeftCorner<3, 3>().setZero();
    X.template bottomRightCorner<3, 3>() = R;
    return X;
  }
};

// ---------------------------------------------------------------------------------------------
// Spatial inertia about the frame origin (see the header comment).
template <typename S>
struct Inertia {
  S m = S(0);
  Vector3<S> h = Vector3<S>::Zero();  // m * c
  Matrix3<S> I = Matrix3<S>::Zero();  // rotational inertia about the frame origin

  Inertia() = default;
  Inertia(const S& m_, const Vector3<S>& h_, const Matrix3<S>& I_) : m(m_), h(h_), I(I_) {}
  static Inertia Zero() { return Inertia(); }

  // From mass, centre of mass c and rotational inertia about the CoM (frame axes).
  static Inertia from_com(const S& mass, const Vector3<S>& c, const Matrix3<S>& I_com) {
    const Matrix3<S> C = skew<S>(c);
    Matrix3<S> I_o = I_com - mass * (C * C);
    symmetrize_from_lower<S>(I_o);
    return Inertia(mass, mass * c, I_o);
  }

  template <typename T>
  Inertia<T> cast() const {
    return Inertia<T>(T(m), h.template cast<T>(), I.template cast<T>());
  }

  Vector3<S> com() const { return h / m; }  // undefined for m = 0
  // Rotational inertia about the centre of mass (m > 0).
  Matrix3<S> inertia_about_com() const {
    const Vector3<S> c = com();
    const Matrix3<S> C = skew<S>(c);
    return I + m * (C * C);
  }

  Inertia& operator+=(const Inertia& o) {
    m += o.m;
    h += o.h;
    I += o.I;
    return *this;
  }
  Inertia operator+(const Inertia& o) const {
    Inertia r(*this);
    r += o;
    return r;
  }

  // Momentum of a motion: [m v - h x w; I w + h x v].
  Force<S> operator*(const Motion<S>& v) const {
    const Vector3<S> vl = lin(v), vw = ang(v);
    return stack<S>(m * vl - cross<S>(h, vw), I * vw + cross<S>(h, vl));
  }

  // 6x6 matrix [m 1, -[h]; [h], I].
  Eigen::Matrix<S, 6, 6> matrix() const {
    Eigen::Matrix<S, 6, 6> M;
    M.template topLeftCorner<3, 3>() = m * Matrix3<S>::Identity();
    M.template topRightCorner<3, 3>() = -skew<S>(h);
    M.template bottomLeftCorner<3, 3>() = skew<S>(h);
    M.template bottomRightCorner<3, 3>() = I;
    return M;
  }

  // Kinetic-energy quadratic form v^T Y v.
  S vtiv(const Motion<S>& v) const { return v.dot((*this) * v); }
};

// Inertia expressed in B -> the same body's inertia expressed in A (aMb.act(Y)).
template <typename S>
inline Inertia<S> act_inertia(const SE3<S>& M, const Inertia<S>& Y) {
  const Vector3<S> hr = M.R * Y.h;
  const Matrix3<S> P = skew<S>(M.p);
  const Matrix3<S> H = skew<S>(hr);
  Matrix3<S> I = M.R * Y.I * M.R.transpose() - H * P - P * H - Y.m * (P * P);
  symmetrize_from_lower<S>(I);  // exactly symmetric, as Pinocchio's Symmetric3
  return Inertia<S>(Y.m, hr + Y.m * M.p, I);
}

// Pure translations (R = identity), used for joints whose liMi has no rotation.
// translate_inv_motion(p, m) = SE3(I, p).act_inv_motion(m), etc.
template <typename S>
inline Motion<S> translate_inv_motion(const Vector3<S>& p, const Motion<S>& m) {
  const Vector3<S> mw = ang(m);
  return stack<S>(lin(m) - cross<S>(p, mw), mw);
}
template <typename S>
inline Force<S> translate_force(const Vector3<S>& p, const Force<S>& f) {
  const Vector3<S> fl = lin(f);
  return stack<S>(fl, ang(f) + cross<S>(p, fl));
}
template <typename S>
inline Inertia<S> translate_inertia(const Vector3<S>& p, const Inertia<S>& Y) {
  const Matrix3<S> P = skew<S>(p);
  const Matrix3<S> H = skew<S>(Y.h);
  Matrix3<S> I = Y.I - H * P - P * H - Y.m * (P * P);
  symmetrize_from_lower<S>(I);
  return Inertia<S>(Y.m, Y.h + Y.m * p, I);
}

// Rotation matrix of a quaternion stored (x, y, z, w), with Eigen's formula
// (Quaternion::toRotationMatrix): the raw coefficients, not renormalised.
template <typename S>
inline Matrix3<S> quat_to_matrix(const S& x, const S& y, const S& z, const S& w) {
  const S tx = S(2) * x, ty = S(2) * y, tz = S(2) * z;
  const S twx = tx * w, twy = ty * w, twz = tz * w;
  const S txx = tx * x, txy = ty * x, txz = tz * x;
  const S tyy = ty * y, tyz = tz * y, tzz = tz * z;
  Matrix3<S> R;
  R(0, 0) = S(1) - (tyy + tzz);
  R(0, 1) = txy - twz;
  R(0, 2) = txz + twy;
  R(1, 0) = txy + twz;
  R(1, 1) = S(1) - (txx + tzz);
  R(1, 2) = tyz - twx;
  R(2, 0) = txz - twy;
  R(2, 1) = tyz + twx;
  R(2, 2) = S(1) - (txx + tyy);
  return R;
}

}  // namespace belay::rbd
