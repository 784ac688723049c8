// belay::models — the classic benchmark models (their cards: docs/benchmark_problems.md B1-B4),
// usable as C++ classes and as "model" plugins (cart_pole, van_der_pol, brachistochrone,
// hanging_chain). The dynamics are templated on the scalar (double or sym::Expr): the plugins
// trace them with symbols, tests and tools evaluate them with doubles.
//
// Bounds: the models declare none (the benchmark bounds belong in configs); guesses are 0, except
// hanging_chain's, which are its rest configuration along x (the card's x(0)).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "belay/config/options.hpp"
#include "belay/config/schema.hpp"
#include "belay/ocp/model.hpp"

namespace belay::models {

template <class S>
using Vec = Eigen::Matrix<S, Eigen::Dynamic, 1>;

// B1: cart-pole. x = [q1 (cart position), q2 (pole angle, 0 = hanging down), dq1, dq2], u = [u]
// (force on the cart).
class CartPole : public ocp::Model {
 public:
  struct Params {
    double m_cart = 1.0, m_pole = 0.3, length = 0.5, gravity = 9.81;
  };
  CartPole() = default;
  explicit CartPole(const Params& p) : p_(p) {}
  explicit CartPole(const config::Options& options);
  static config::Schema schema();
  const Params& params() const { return p_; }

  std::string name() const override { return "cart_pole"; }
  ocp::VariableSet states() const override;
  ocp::VariableSet controls() const override;
  sym::VectorX dynamics(const sym::VectorX& x, const sym::VectorX& u) const override {
    return rhs(x, u);
  }
  std::vector<std::string> quantities() const override { return {"energy"}; }
  sym::VectorX quantity(std::string_view name, const sym::VectorX& x,
                        const sym::VectorX& u) const override;

  template <class S>
  Vec<S> rhs(const Vec<S>& x, const Vec<S>& u) const {
    using std::cos;
    using std::sin;
    const double m1 = p_.m_cart, m2 = p_.m_pole, l = p_.length, g = p_.gravity;
    const S q2 = x[1], dq1 = x[2], dq2 = x[3];
    const S s = sin(q2), c = cos(q2);
    Vec<S> dx(4);
    dx[0] = dq1;
    dx[1] = dq2;
    dx[2] = (l * m2 * s * dq2 * dq2 + u[0] + m2 * g * c * s) / (m1 + m2 * (1.0 - c * c));
    dx[3] = -(l * m2 * c * s * dq2 * dq2 + u[0] * c + (m1 + m2) * g * s) /
            (l * m1 + l * m2 * (1.0 - c * c));
    return dx;
  }
  // Total mechanical energy (pole a point mass at the tip; potential 0 at the pivot).
  template <class S>
  S energy(const Vec<S>& x) const {
    using std::cos;
    using std::sin;
    const double m1 = p_.m_cart, m2 = p_.m_pole, l = p_.length, g = p_.gravity;
    const S q2 = x[1], dq1 = x[2], dq2 = x[3];
    const S vx = dq1 + l * cos(q2) * dq2, vy = l * sin(q2) * dq2;
    return 0.5 * m1 * dq1 * dq1 + 0.5 * m2 * (vx * vx + vy * vy) - m2 * g * l * cos(q2);
  }

 private:
  Params p_;
};

// B2: Van der Pol oscillator. x = [x1, x2], u = [u]; dx1 = (1 - x2^2) x1 - x2 + u, dx2 = x1.
class VanDerPol : public ocp::Model {
 public:
  VanDerPol() = default;
  static config::Schema schema() { return {}; }

  std::string name() const override { return "van_der_pol"; }
  ocp::VariableSet states() const override;
  ocp::VariableSet controls() const override;
  sym::VectorX dynamics(const sym::VectorX& x, const sym::VectorX& u) const override {
    return rhs(x, u);
  }

  template <class S>
  Vec<S> rhs(const Vec<S>& x, const Vec<S>& u) const {
    Vec<S> dx(2);
    dx[0] = (1.0 - x[1] * x[1]) * x[0] - x[1] + u[0];
    dx[1] = x[0];
    return dx;
  }
};

// B3: brachistochrone. x = [x, y, v], u = [theta]; dx = v sin(theta), dy = -v cos(theta),
// dv = g cos(theta).
class Brachistochrone : public ocp::Model {
 public:
  struct Params {
    double gravity = 9.80665;
  };
  Brachistochrone() = default;
  explicit Brachistochrone(const Params& p) : p_(p) {}
  explicit Brachistochrone(const config::Options& options);
  static config::Schema schema();
  const Params& params() const { return p_; }

  std::string name() const override { return "brachistochrone"; }
  ocp::VariableSet states() const override;
  ocp::VariableSet controls() const override;
  sym::VectorX dynamics(const sym::VectorX& x, const sym::VectorX& u) const override {
    return rhs(x, u);
  }

  template <class S>
  Vec<S> rhs(const Vec<S>& x, const Vec<S>& u) const {
    using std::cos;
    using std::sin;
    Vec<S> dx(3);
    const S s = sin(u[0]), c = cos(u[0]);
    dx[0] = x[2] * s;
    dx[1] = -x[2] * c;
    dx[2] = p_.gravity * c;
    return dx;
  }

 private:
  Params p_;
};

// B4: hanging chain of n masses. x = [p1[0..2] .. pn[0..2], v1[0..2] .. vn[0..2], pe[0..2]]
// (nx = 6n + 3), u = u[0..2] (the velocity of the free end pe). p_0 = 0 is fixed; link k = 1..n+1
// joins p_{k-1} and p_k (p_{n+1} = pe) with force f_k = D (1 - L / |d_k|) d_k, d_k = p_k - p_{k-1};
// dv_i = (f_{i+1} - f_i) / m + [0, 0, -g].
class HangingChain : public ocp::Model {
 public:
  struct Params {
    int n = 5;
    double m = 0.1, D = 20.0, L = 0.2, g = 9.81;
  };
  HangingChain() = default;
  explicit HangingChain(const Params& p);
  explicit HangingChain(const config::Options& options);
  static config::Schema schema();
  const Params& params() const { return p_; }
  int nx() const { return 6 * p_.n + 3; }

  std::string name() const override { return "hanging_chain"; }
  ocp::VariableSet states() const override;
  ocp::VariableSet controls() const override;
  sym::VectorX dynamics(const sym::VectorX& x, const sym::VectorX& u) const override {
    return rhs(x, u);
  }
  // The rest state along x of the card: p_i = (i L, 0, 0), v_i = 0, pe = ((n+1) L, 0, 0).
  Eigen::VectorXd rest_state() const;

  template <class S>
  Vec<S> rhs(const Vec<S>& x, const Vec<S>& u) const {
    using std::sqrt;
    const int n = p_.n;
    auto pos = [&](int k, int j) -> S {  // p_k[j], k = 0..n+1
      if (k == 0) return S(0.0);
      if (k == n + 1) return x[6 * n + j];
      return x[3 * (k - 1) + j];
    };
    // Link forces f_k, k = 1..n+1.
    std::vector<S> f(static_cast<std::size_t>(3 * (n + 2)), S(0.0));
    for (int k = 1; k <= n + 1; ++k) {
      S d[3];
      for (int j = 0; j < 3; ++j) d[j] = pos(k, j) - pos(k - 1, j);
      const S len = sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      const S scale = p_.D * (1.0 - p_.L / len);
      for (int j = 0; j < 3; ++j) f[static_cast<std::size_t>(3 * k + j)] = scale * d[j];
    }
    Vec<S> dx(nx());
    for (int i = 1; i <= n; ++i)
      for (int j = 0; j < 3; ++j) {
        dx[3 * (i - 1) + j] = x[3 * n + 3 * (i - 1) + j];
        S a = (f[static_cast<std::size_t>(3 * (i + 1) + j)] -
               f[static_cast<std::size_t>(3 * i + j)]) /
              p_.m;
        if (j == 2) a = a - p_.g;
        dx[3 * n + 3 * (i - 1) + j] = a;
      }
    for (int j = 0; j < 3; ++j) dx[6 * n + j] = u[j];
    return dx;
  }

 private:
  Params p_;
};

}  // namespace belay::models
