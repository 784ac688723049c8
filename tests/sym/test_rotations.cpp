// Eigen geometry traced into expressions: quaternions, rotation matrices,
// angle-axis, cross products, fixed and dynamic products, blocks, transposes.
// The traced Function must agree with the double instantiation of the same
// template, and its Jacobian with finite differences.
#include <catch2/catch.hpp>

#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "belay/sym/function.hpp"
#include "fd.hpp"

using belay::sym::Expr;
using belay::sym::Function;
using belay::sym::VectorX;
using namespace symtest;

namespace {

constexpr int kGemmRows = 6, kGemmInner = 8,
              kGemmCols = 6;  // large enough for Eigen's blocked GEMM path
constexpr int kInputs =
    4 + 4 + 1 + 3 + 3 + 3 + 12 + 8 + kGemmRows * kGemmInner + kGemmInner * kGemmCols;

template <typename T, typename Derived>
void append(std::vector<T>& out, const Eigen::MatrixBase<Derived>& m) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) out.push_back(m(i, j));
}

// Unit quaternion from 4 raw numbers (no Eigen::normalized(): it branches on the norm).
template <typename T>
Eigen::Quaternion<T> unit_quaternion(const T* c) {
  using std::sqrt;
  Eigen::Quaternion<T> q(c[0], c[1], c[2], c[3]);  // w, x, y, z
  const T n = sqrt(q.squaredNorm());
  q.coeffs() /= n;
  return q;
}

template <typename T>
std::vector<T> geometry(const std::vector<T>& x) {
  using std::sqrt;
  using Mat3 = Eigen::Matrix<T, 3, 3>;
  using Vec3 = Eigen::Matrix<T, 3, 1>;
  using MatX = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>;
  int k = 0;
  auto next = [&]() { return x[static_cast<std::size_t>(k++)]; };

  const Eigen::Quaternion<T> q1 = unit_quaternion(&x[0]);
  const Eigen::Quaternion<T> q2 = unit_quaternion(&x[4]);
  k = 8;
  const T angle = next();
  Vec3 axis;
  axis << next(), next(), next();
  axis /= sqrt(axis.squaredNorm());
  Vec3 v, w;
  v << next(), next(), next();
  w << next(), next(), next();
  MatX A(3, 4), B(4, 2), C(kGemmRows, kGemmInner), D(kGemmInner, kGemmCols);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 3; ++i) A(i, j) = next();
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i) B(i, j) = next();
  for (int j = 0; j < kGemmInner; ++j)
    for (int i = 0; i < kGemmRows; ++i) C(i, j) = next();
  for (int j = 0; j < kGemmCols; ++j)
    for (int i = 0; i < kGemmInner; ++i) D(i, j) = next();

  std::vector<T> out;
  // Quaternion algebra.
  const Eigen::Quaternion<T> q12 = q1 * q2;
  append(out, q12.coeffs());
  append(out, (q1.conjugate() * q2).vec());
  out.push_back(q1.dot(q2));
  const Mat3 R1 = q1.toRotationMatrix(), R2 = q2.toRotationMatrix();
  const Mat3 R12 = q12.toRotationMatrix();
  append(out, R12);
  append(out, R1 * R2);  // equals R12 numerically, built differently
  append(out, Vec3(q1 * v));
  append(out, Vec3(q1._transformVector(w)));
  // Angle-axis.
  const Eigen::AngleAxis<T> aa(angle, axis);
  const Mat3 Ra = aa.toRotationMatrix();
  append(out, Ra);
  const Eigen::Quaternion<T> qa(aa);
  append(out, qa.coeffs());
  append(out, Vec3(qa * w - Ra * w));  // zero numerically
  // Cross products, transposes, 3x3 products, blocks.
  append(out, v.cross(w));
  append(out, Vec3((R1 * v).cross(R2.transpose() * w)));
  const Mat3 P = R1 * R2.transpose() * Ra;
  append(out, P);
  append(out, Mat3(P.transpose() * P));  // identity numerically
  out.push_back(P.determinant());
  out.push_back(P.trace());
  Mat3 skew;
  skew << T(0), -v(2), v(1), v(2), T(0), -v(0), -v(1), v(0), T(0);
  append(out, Vec3(skew * w - v.cross(w)));  // zero numerically
  const Eigen::Matrix<T, 2, 2> blk =
      P.template block<2, 2>(1, 0) * R12.template topLeftCorner<2, 2>();
  append(out, blk);
  append(out, Vec3(P.row(0).transpose() + R1.col(2) * v.dot(w)));
  append(out, Eigen::Matrix<T, 1, 3>(P.template bottomRows<1>() * Ra));
  const Mat3 G = Mat3::Identity() * T(2.0) + T(0.3) * P;
  append(out, Mat3(G.inverse()));
  out.push_back(v.norm());
  append(out, Vec3(v.cwiseProduct(w)));
  // Dynamic sizes: small (coefficient-based) and larger (blocked GEMM) products.
  append(out, MatX(A * B));
  append(out, MatX(A.transpose() * A));
  append(out, MatX(A.block(1, 1, 2, 3) * B.block(1, 0, 3, 2)));
  append(out, MatX(C * D));
  append(out, MatX(D.transpose() * C.transpose()));
  const Eigen::Matrix<T, Eigen::Dynamic, 1> col = D.col(1);
  append(out, Eigen::Matrix<T, Eigen::Dynamic, 1>(C * col));  // GEMV
  return out;
}

Vec random_geometry_input(std::mt19937& rng) {
  Vec x = random_vec(rng, kInputs, -1.0, 1.0);
  // Keep the quaternions and the axis away from zero.
  x[0] += 1.5;
  x[4] -= 1.5;
  x[9] += 1.5;
  return x;
}

}  // namespace

TEST_CASE("geometry traces into expressions: values and derivatives", "[rotations]") {
  VectorX xs = belay::sym::symbols("x", kInputs);
  std::vector<Expr> xv(xs.data(), xs.data() + xs.size());
  const std::vector<Expr> ex = geometry(xv);
  VectorX ev(static_cast<Eigen::Index>(ex.size()));
  for (std::size_t i = 0; i < ex.size(); ++i) ev(static_cast<Eigen::Index>(i)) = ex[i];
  const Function f("geometry", {{"x", xs}}, {{"y", ev}});
  const Function jac = f.jacobian(0, 0);
  CHECK(f.nnz_out(0) == static_cast<int>(ex.size()));

  std::mt19937 rng(42);
  for (int trial = 0; trial < 3; ++trial) {
    INFO("trial " << trial);
    const Vec x = random_geometry_input(rng);
    const Vec ref = geometry(x);
    const Vec y = f({x})[0];
    REQUIRE(y.size() == ref.size());
    for (std::size_t i = 0; i < y.size(); ++i) {
      INFO("output " << i);
      CHECK(close(y[i], ref[i], 1e-12));
    }
    if (trial > 0) continue;  // finite differences once (134 inputs: the slow part under ASan)
    const FdJacobian fd = fd_jacobian(as_map(f, 0, 0, {x}), x);
    CHECK(fd.reliable);
    CHECK(compare(eval_dense(jac, 0, {x}), fd.J, &jac.sparsity_out(0)) == "");
  }
}

TEST_CASE("rotation matrices from unit quaternions are orthonormal", "[rotations]") {
  VectorX c = belay::sym::symbols("c", 4);
  const Eigen::Quaternion<Expr> q = unit_quaternion(c.data());
  const Eigen::Matrix<Expr, 3, 3> R = q.toRotationMatrix();
  const Eigen::Matrix<Expr, 3, 3> RtR = R.transpose() * R;
  const Function f("orthonormal", {{"c", c}}, {{"RtR", RtR}, {"det", R.determinant()}});
  std::mt19937 rng(3);
  for (int t = 0; t < 5; ++t) {
    Vec cv = random_vec(rng, 4);
    cv[0] += 2.0;
    const auto r = f({cv});
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i)
        CHECK(close(r[0][static_cast<std::size_t>(3 * j + i)], i == j ? 1.0 : 0.0, 1e-12));
    CHECK(close(r[1][0], 1.0, 1e-12));
  }
}

TEST_CASE("structure of traced rotations: zeros stay structural", "[rotations]") {
  // A rotation about z: the off-diagonal third row and column are exact zeros.
  // (R(2,2) is (1 - cos) + cos: equal to 1, but no algebra beyond the listed
  // identities is done, so it still depends on theta.)
  Expr t = Expr::symbol("theta");
  const Eigen::AngleAxis<Expr> aa(t, Eigen::Matrix<Expr, 3, 1>(Expr(0.0), Expr(0.0), Expr(1.0)));
  const Eigen::Matrix<Expr, 3, 3> R = aa.toRotationMatrix();
  CHECK(R(2, 0).is_zero());
  CHECK(R(2, 1).is_zero());
  CHECK(R(0, 2).is_zero());
  CHECK(R(1, 2).is_zero());
  const Function f("rot_z", {{"theta", t}}, {{"R", R}});
  // Column-major entries (0,0) (1,0) (0,1) (1,1) (2,2): indices 0, 1, 3, 4, 8.
  const belay::sym::Sparsity dep =
      belay::sym::Sparsity::from_triplets(9, 1, {0, 1, 3, 4, 8}, {0, 0, 0, 0, 0});
  CHECK(f.jac_sparsity(0, 0) == dep);
  CHECK(f.jacobian(0, 0).sparsity_out(0) == dep);
  const Vec r = f({{0.3}})[0];
  CHECK(r[8] == 1.0);
  CHECK(close(r[0], std::cos(0.3), 1e-15));
  CHECK(close(r[1], std::sin(0.3), 1e-15));
  // Products with a diagonal matrix: no arithmetic on the zeros.
  Eigen::Matrix<Expr, 3, 3> Dg = Eigen::Matrix<Expr, 3, 3>::Zero();
  Dg(0, 0) = Expr::symbol("d0");
  Dg(1, 1) = Expr::symbol("d1");
  Dg(2, 2) = Expr::symbol("d2");
  const Eigen::Matrix<Expr, 3, 3> RD = R * Dg;
  CHECK(RD(2, 0).is_zero());
  CHECK(RD(0, 2).is_zero());
  CHECK(RD(0, 0).is_same(R(0, 0) * Dg(0, 0)));
  CHECK(RD(2, 2).is_same(R(2, 2) * Dg(2, 2)));
  // A constant rotation about z by zero is folded to the identity.
  const Eigen::Matrix<Expr, 3, 3> I0 =
      Eigen::AngleAxis<Expr>(Expr(0.0), Eigen::Matrix<Expr, 3, 1>(Expr(0.0), Expr(0.0), Expr(1.0)))
          .toRotationMatrix();
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) CHECK(I0(i, j).is_constant());
  CHECK(I0(2, 2).is_one());
  CHECK(I0(0, 1).is_zero());
}

TEST_CASE("Eigen code that branches on values throws instead of tracing a wrong branch",
          "[rotations]") {
  Eigen::Matrix<Expr, 3, 1> v(Expr::symbol("a"), Expr::symbol("b"), Expr::symbol("c"));
  // MatrixBase::normalized() tests the norm against zero.
  using Vec3 = Eigen::Matrix<Expr, 3, 1>;
  CHECK_THROWS_AS(Vec3(v.normalized()), std::logic_error);
  // With constants the same code runs (the test folds).
  Eigen::Matrix<Expr, 3, 1> k(Expr(3.0), Expr(0.0), Expr(4.0));
  const Eigen::Matrix<Expr, 3, 1> kn = k.normalized();
  CHECK(kn(0).value() == Approx(0.6).epsilon(1e-15));
  CHECK(kn(1).is_zero());
  CHECK(kn(2).value() == Approx(0.8).epsilon(1e-15));
}
