// A planar 3-link pendulum, written once as templates on the scalar:
//   inverse_dynamics: recursive Newton-Euler, tau = M(q) qdd + C(q, qd) qd + g(q);
//   kinetic_energy / potential_energy: the closed-form Lagrangian, for an
//   independent cross-check (tau = d/dt dT/dqd - dT/dq + dV/dq).
// Joint angles are relative; gravity points along -y.
#pragma once

#include <Eigen/Core>

#include "belay/sym/expr.hpp"

namespace symtest::pendulum {

inline constexpr int kLinks = 3;
inline constexpr double kMass[kLinks] = {1.2, 0.9, 0.6};
inline constexpr double kLength[kLinks] = {0.8, 0.7, 0.5};
inline constexpr double kCom[kLinks] = {0.35, 0.3, 0.25};       // along the link, from its joint
inline constexpr double kInertia[kLinks] = {0.06, 0.04, 0.02};  // about the centre of mass
inline constexpr double kGravity = 9.81;

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Vec2 = Eigen::Matrix<T, 2, 1>;

template <typename T>
T cross2(const Vec2<T>& a, const Vec2<T>& b) {
  return a(0) * b(1) - a(1) * b(0);
}

template <typename T>
Vec3<T> inverse_dynamics(const Vec3<T>& q, const Vec3<T>& qd, const Vec3<T>& qdd) {
  using std::cos;
  using std::sin;
  T theta(0.0), omega(0.0), alpha(0.0);
  Vec2<T> a_joint(T(0.0), T(kGravity));  // base accelerates upwards: gravity
  Vec2<T> e[kLinks], a_com[kLinks];
  T alphas[kLinks];
  for (int i = 0; i < kLinks; ++i) {
    theta += q(i);
    omega += qd(i);
    alpha += qdd(i);
    alphas[i] = alpha;
    e[i] = Vec2<T>(cos(theta), sin(theta));
    const Vec2<T> perp(-e[i](1), e[i](0));
    const Vec2<T> acc = alpha * perp - omega * omega * e[i];  // per unit length along the link
    a_com[i] = a_joint + kCom[i] * acc;
    a_joint = a_joint + kLength[i] * acc;
  }
  Vec3<T> tau;
  Vec2<T> f_next(T(0.0), T(0.0));
  T n_next(0.0);
  for (int i = kLinks - 1; i >= 0; --i) {
    const Vec2<T> ma = kMass[i] * a_com[i];
    const Vec2<T> f = ma + f_next;
    const Vec2<T> rc = kCom[i] * e[i], rl = kLength[i] * e[i];
    const T n = kInertia[i] * alphas[i] + n_next + cross2(rc, ma) + cross2(rl, f_next);
    tau(i) = n;
    f_next = f;
    n_next = n;
  }
  return tau;
}

template <typename T>
T kinetic_energy(const Vec3<T>& q, const Vec3<T>& qd) {
  using std::cos;
  using std::sin;
  T theta(0.0), omega(0.0), energy(0.0);
  Vec2<T> v_joint(T(0.0), T(0.0));
  for (int i = 0; i < kLinks; ++i) {
    theta += q(i);
    omega += qd(i);
    const Vec2<T> perp(-sin(theta), cos(theta));
    const Vec2<T> v_com = v_joint + kCom[i] * omega * perp;
    energy += 0.5 * kMass[i] * v_com.squaredNorm() + 0.5 * kInertia[i] * omega * omega;
    v_joint = v_joint + kLength[i] * omega * perp;
  }
  return energy;
}

template <typename T>
T potential_energy(const Vec3<T>& q) {
  using std::sin;
  T theta(0.0), y(0.0), energy(0.0);
  for (int i = 0; i < kLinks; ++i) {
    theta += q(i);
    energy += kMass[i] * kGravity * (y + kCom[i] * sin(theta));
    y += kLength[i] * sin(theta);
  }
  return energy;
}

}  // namespace symtest::pendulum
