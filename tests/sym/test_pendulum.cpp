// Inverse dynamics of a planar 3-link pendulum, one template for double and Expr.
#include <catch2/catch.hpp>

#include <random>
#include <vector>

#include "belay/sym/function.hpp"
#include "fd.hpp"
#include "pendulum.hpp"

using belay::sym::Expr;
using belay::sym::Function;
using belay::sym::MatrixX;
using belay::sym::Sparsity;
using belay::sym::VectorX;
using namespace symtest;
namespace pd = symtest::pendulum;

namespace {

using V3 = Eigen::Vector3d;
using E3 = pd::Vec3<Expr>;

E3 to3(const VectorX& v) {
  return E3(v(0), v(1), v(2));
}
V3 to3(const Vec& v) {
  return V3(v[0], v[1], v[2]);
}
VectorX toX(const E3& v) {
  VectorX r(3);
  r << v(0), v(1), v(2);
  return r;
}

struct Model {
  VectorX q = belay::sym::symbols("q", 3), qd = belay::sym::symbols("qd", 3),
          qdd = belay::sym::symbols("qdd", 3);
  Function f;       // (q, qd, qdd) -> tau
  Function f_flat;  // z = (q, qd, qdd) -> tau
  Model() {
    const E3 tau = pd::inverse_dynamics<Expr>(to3(q), to3(qd), to3(qdd));
    f = Function("pendulum_id", {{"q", q}, {"qd", qd}, {"qdd", qdd}}, {{"tau", toX(tau)}});
    VectorX z = belay::sym::symbols("z", 9);
    const E3 tz = pd::inverse_dynamics<Expr>(E3(z(0), z(1), z(2)), E3(z(3), z(4), z(5)),
                                             E3(z(6), z(7), z(8)));
    f_flat = Function("pendulum_id_flat", {{"z", z}}, {{"tau", toX(tz)}});
  }
};

const Model& model() {
  static const Model m;
  return m;
}

struct Point {
  Vec q, qd, qdd;
};
Point random_point(std::mt19937& rng) {
  return {random_vec(rng, 3, -2, 2), random_vec(rng, 3, -2, 2), random_vec(rng, 3, -2, 2)};
}

}  // namespace

TEST_CASE("pendulum: traced values equal the double instantiation", "[pendulum]") {
  const Model& m = model();
  CHECK(m.f.n_in() == 3);
  CHECK(m.f.name_in(2) == "qdd");
  CHECK(m.f.sparsity_out(0) == Sparsity::dense(3, 1));
  std::mt19937 rng(11);
  for (int t = 0; t < 10; ++t) {
    const Point p = random_point(rng);
    const V3 ref = pd::inverse_dynamics<double>(to3(p.q), to3(p.qd), to3(p.qdd));
    const Vec tau = m.f({p.q, p.qd, p.qdd})[0];
    Vec z = p.q;
    z.insert(z.end(), p.qd.begin(), p.qd.end());
    z.insert(z.end(), p.qdd.begin(), p.qdd.end());
    const Vec tau2 = m.f_flat({z})[0];
    for (int i = 0; i < 3; ++i) {
      CHECK(close(tau[static_cast<std::size_t>(i)], ref(i), 1e-12));
      CHECK(tau2[static_cast<std::size_t>(i)] == tau[static_cast<std::size_t>(i)]);
    }
  }
}

TEST_CASE("pendulum: RNEA agrees with the Lagrangian built by symbolic differentiation",
          "[pendulum]") {
  const Model& m = model();
  const E3 q = to3(m.q), qd = to3(m.qd);
  const Expr T = pd::kinetic_energy<Expr>(q, qd);
  const Expr V = pd::potential_energy<Expr>(q);
  const VectorX p = belay::sym::gradient(T, m.qd);          // dT/dqd
  const MatrixX M = belay::sym::jacobian(p, m.qd).dense();  // mass matrix
  const MatrixX Cq = belay::sym::jacobian(p, m.q).dense();  // d(dT/dqd)/dq
  const VectorX dTq = belay::sym::gradient(T, m.q), dVq = belay::sym::gradient(V, m.q);
  VectorX tau(3);
  for (int i = 0; i < 3; ++i) {
    Expr s = dVq(i) - dTq(i);
    for (int j = 0; j < 3; ++j) s += M(i, j) * m.qdd(j) + Cq(i, j) * m.qd(j);
    tau(i) = s;
  }
  const Function lag("pendulum_lagrange", {{"q", m.q}, {"qd", m.qd}, {"qdd", m.qdd}},
                     {{"tau", tau}, {"M", M}});
  const Function mass = m.f.jacobian("tau", "qdd");
  std::mt19937 rng(12);
  for (int t = 0; t < 10; ++t) {
    const Point pt = random_point(rng);
    const auto a = lag({pt.q, pt.qd, pt.qdd});
    const Vec b = m.f({pt.q, pt.qd, pt.qdd})[0];
    for (int i = 0; i < 3; ++i)
      CHECK(close(a[0][static_cast<std::size_t>(i)], b[static_cast<std::size_t>(i)], 1e-10));
    // The RNEA Jacobian w.r.t. qdd is the mass matrix: symmetric, positive definite.
    const Eigen::MatrixXd Mr = eval_dense(mass, 0, {pt.q, pt.qd, pt.qdd});
    const Eigen::MatrixXd Ml = Eigen::Map<const Eigen::MatrixXd>(a[1].data(), 3, 3);
    CHECK(compare(Mr, Ml, nullptr, 1e-10) == "");
    CHECK(compare(Mr, Mr.transpose(), nullptr, 1e-12) == "");
    CHECK(Eigen::LLT<Eigen::MatrixXd>(Mr).info() == Eigen::Success);
  }
}

TEST_CASE("pendulum: Jacobians w.r.t. q, qd, qdd equal finite differences", "[pendulum]") {
  const Model& m = model();
  std::mt19937 rng(13);
  const Function jz = m.f_flat.jacobian(0, 0);
  CHECK(jz.sparsity_out(0) == Sparsity::dense(3, 9));
  for (int t = 0; t < 4; ++t) {
    const Point p = random_point(rng);
    const std::vector<Vec> args{p.q, p.qd, p.qdd};
    for (int in = 0; in < 3; ++in) {
      INFO("input " << m.f.name_in(in));
      const Function j = m.f.jacobian(0, in);
      REQUIRE(j.n_in() == 3);
      const FdJacobian fd =
          fd_jacobian(as_map(m.f, 0, in, args), args[static_cast<std::size_t>(in)]);
      CHECK(fd.reliable);
      CHECK(compare(eval_dense(j, 0, args), fd.J, &j.sparsity_out(0)) == "");
      CHECK(j.sparsity_out(0) == m.f.jac_sparsity(0, in));
    }
    Vec z = p.q;
    z.insert(z.end(), p.qd.begin(), p.qd.end());
    z.insert(z.end(), p.qdd.begin(), p.qdd.end());
    const FdJacobian fdz = fd_jacobian(as_map(m.f_flat, 0, 0, {z}), z);
    CHECK(compare(eval_dense(jz, 0, {z}), fdz.J) == "");
  }
  // tau is linear in qdd: its Jacobian w.r.t. qdd does not depend on qdd.
  CHECK(m.f.jacobian(0, 2).jac_sparsity(0, 2).nnz() == 0);
  // Nor on qd (the mass matrix depends on q only).
  CHECK(m.f.jacobian(0, 2).jac_sparsity(0, 1).nnz() == 0);
}

TEST_CASE("pendulum: Lagrangian Hessian equals FD of the gradient of lambda^T tau", "[pendulum]") {
  const Model& m = model();
  const Function lag = m.f.lagrangian_hessian({0, 1, 2}, -1, 0);
  REQUIRE(lag.n_in() == 4);
  CHECK(lag.name_in(3) == "lambda");
  CHECK(lag.nnz_in(3) == 3);
  const Sparsity& sp = lag.sparsity_out(0);
  CHECK(sp.rows() == 9);
  CHECK(sp.cols() == 9);
  CHECK(is_lower(sp));
  // tau is linear in qdd and qd enters only quadratically through C(q, qd) qd:
  // no qdd-qdd block, and no qdd-qd block.
  for (int r = 6; r < 9; ++r) {
    for (int c = 6; c <= r; ++c) CHECK_FALSE(sp.has(r, c));
    for (int c = 3; c < 6; ++c) CHECK_FALSE(sp.has(r, c));
  }
  const Function jz = m.f_flat.jacobian(0, 0);
  std::mt19937 rng(14);
  for (int t = 0; t < 4; ++t) {
    const Point p = random_point(rng);
    const Vec lambda = random_vec(rng, 3);
    Vec z = p.q;
    z.insert(z.end(), p.qd.begin(), p.qd.end());
    z.insert(z.end(), p.qdd.begin(), p.qdd.end());
    // Gradient of lambda^T tau over z, from the compiled Jacobian.
    auto grad = [&](const Vec& zz) {
      const Eigen::MatrixXd J = eval_dense(jz, 0, {zz});
      const Eigen::VectorXd g = J.transpose() * Eigen::Map<const Eigen::VectorXd>(lambda.data(), 3);
      return Vec(g.data(), g.data() + g.size());
    };
    const FdJacobian fd = fd_jacobian(grad, z);
    CHECK(fd.reliable);
    const Eigen::MatrixXd H = symmetric_from_lower(sp, lag({p.q, p.qd, p.qdd, lambda})[0]);
    const Sparsity sym = sp.unite(sp.transpose());
    CHECK(compare(H, fd.J, &sym, 1e-6) == "");
  }
}

TEST_CASE("pendulum: derivative of a derivative agrees with FD of the compiled derivative",
          "[pendulum]") {
  const Model& m = model();
  const Function j = m.f.jacobian(0, 0);  // dtau/dq, 3 x 3
  REQUIRE(j.n_in() == 3);
  for (int in = 0; in < 3; ++in) {
    INFO("second derivative w.r.t. " << m.f.name_in(in));
    const Function jj = j.jacobian(0, in);  // d vec(dtau/dq) / d in, 9 x 3
    CHECK(jj.sparsity_out(0).rows() == 9);
    CHECK(jj.sparsity_out(0).cols() == 3);
    // jac_sparsity counts rows by nonzeros of the output, the Jacobian by its
    // elements: the same here because dtau/dq is dense.
    REQUIRE(j.sparsity_out(0).is_dense());
    CHECK(jj.sparsity_out(0) == j.jac_sparsity(0, in));
    // Third order, to be sure derivatives are again differentiable Functions.
    const Function jjj = jj.jacobian(0, 0);
    CHECK(jjj.sparsity_out(0).cols() == 3);
    std::mt19937 rng(15 + static_cast<unsigned>(in));
    for (int t = 0; t < 3; ++t) {
      const Point p = random_point(rng);
      const std::vector<Vec> args{p.q, p.qd, p.qdd};
      const FdJacobian fd = fd_jacobian(as_map(j, 0, in, args), args[static_cast<std::size_t>(in)]);
      CHECK(fd.reliable);
      CHECK(compare(eval_dense(jj, 0, args), fd.J, &jj.sparsity_out(0)) == "");
      const FdJacobian fd3 = fd_jacobian(as_map(jj, 0, 0, args), p.q);
      CHECK(compare(eval_dense(jjj, 0, args), fd3.J, &jjj.sparsity_out(0), 1e-5) == "");
    }
  }
}
