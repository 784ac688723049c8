// Derivatives of random compositions of every operation against finite
// differences, and exact structural sparsity of Jacobians and Hessians.
#include <catch2/catch.hpp>

#include <map>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "belay/sym/function.hpp"
#include "fd.hpp"
#include "random_expr.hpp"

using belay::sym::Expr;
using belay::sym::Function;
using belay::sym::MatrixX;
using belay::sym::SparseExpr;
using belay::sym::Sparsity;
using belay::sym::VectorX;
using namespace symtest;

namespace {

constexpr int kN = 4;      // inputs
constexpr int kM = 3;      // vector outputs
constexpr int kDepth = 3;  // tree depth below the root

// The random formula: outputs y (kM trees, the first rooted at `root`) and a
// scalar s (rooted at `root` too), over inputs x.
template <typename T>
std::pair<std::vector<T>, T> formula(unsigned seed, Kind root, int depth, const std::vector<T>& x) {
  std::mt19937 rng(seed);
  RandomTree<T> gen(rng, x);
  std::vector<T> y;
  for (int i = 0; i < kM; ++i) y.push_back(gen.make(depth, i == 0 ? root : Kind::Count));
  T s = gen.make(depth, root);
  return {y, s};
}

Function build(unsigned seed, Kind root, int depth) {
  VectorX x = belay::sym::symbols("x", kN);
  std::vector<Expr> xv(x.data(), x.data() + x.size());
  auto [y, s] = formula<Expr>(seed, root, depth, xv);
  VectorX yv(kM);
  for (int i = 0; i < kM; ++i) yv(i) = y[static_cast<std::size_t>(i)];
  return Function(std::string("rand_") + kind_name(root) + "_" + std::to_string(seed), {{"x", x}},
                  {{"y", yv}, {"s", s}});
}

// Entries of a pattern as a set (for subset tests).
std::set<std::pair<int, int>> entries(const Sparsity& sp) {
  std::set<std::pair<int, int>> s;
  const auto r = sp.row_of_nz(), c = sp.col_of_nz();
  for (std::size_t k = 0; k < r.size(); ++k) s.insert({r[k], c[k]});
  return s;
}

bool subset(const Sparsity& a, const Sparsity& b) {
  const auto sa = entries(a), sb = entries(b);
  for (const auto& e : sa)
    if (!sb.count(e)) return false;
  return true;
}

struct RandomStats {
  int checked = 0, skipped = 0;
};

// Builds one random Function and checks values, Jacobian, gradient, Hessian
// and Lagrangian Hessian at up to two random points away from kinks.
void check_random_function(unsigned seed, Kind kind, int depth, RandomStats& stats) {
  INFO("root " << kind_name(kind) << ", seed " << seed << ", depth " << depth);
  const Function f = build(seed, kind, depth);
  REQUIRE(f.n_in() == 1);
  REQUIRE(f.n_out() == 2);
  const Function jac = f.jacobian(0, 0);
  const Function grad = f.gradient(1, 0);
  const Function hess = f.hessian(1, 0);
  const Function lag = f.lagrangian_hessian({0}, 1, 0);
  REQUIRE(lag.n_in() == 3);
  CHECK(lag.name_in(1) == "sigma");
  CHECK(lag.name_in(2) == "lambda");
  CHECK(lag.name_out(0) == "hess_lag");
  CHECK(jac.sparsity_out(0).rows() == kM);
  CHECK(jac.sparsity_out(0).cols() == kN);
  CHECK(grad.sparsity_out(0) == Sparsity::dense(kN, 1));
  CHECK(hess.sparsity_out(0).rows() == kN);
  CHECK(hess.sparsity_out(0).cols() == kN);
  CHECK(is_lower(hess.sparsity_out(0)));
  CHECK(is_lower(lag.sparsity_out(0)));
  // The Jacobian pattern is structural: within the graph dependency.
  CHECK(subset(jac.sparsity_out(0), f.jac_sparsity(0, 0)));
  CHECK(f.jac_sparsity(1, 0).rows() == 1);

  std::mt19937 prng(seed + 77);
  int accepted = 0;
  for (int attempt = 0; attempt < 8 && accepted < 2; ++attempt) {
    const Vec x = random_vec(prng, kN);
    const Vec lambda = random_vec(prng, kM);
    const double sigma = random_vec(prng, 1, 0.5, 2.0)[0];
    INFO("point " << attempt << ": x = " << x[0] << ", " << x[1] << ", " << x[2] << ", " << x[3]);

    // Values equal the same formula in double (at every point).
    const auto res = f({x});
    const auto [yd, sd] = formula<double>(seed, kind, depth, x);
    for (int i = 0; i < kM; ++i)
      CHECK(close(res[0][static_cast<std::size_t>(i)], yd[static_cast<std::size_t>(i)], 1e-12));
    CHECK(close(res[1][0], sd, 1e-12));

    // Finite differences; skip points next to a kink or jump.
    const FdJacobian fdj = fd_jacobian(as_map(f, 0, 0, {x}), x);
    const FdJacobian fdg = fd_jacobian(as_map(f, 1, 0, {x}), x);
    auto lag_grad = [&](const Vec& xx) {
      const Eigen::MatrixXd j = eval_dense(jac, 0, {xx});
      const Eigen::MatrixXd g = eval_dense(grad, 0, {xx});
      Eigen::VectorXd l = Eigen::Map<const Eigen::VectorXd>(lambda.data(), kM);
      Eigen::VectorXd r = sigma * g.col(0) + j.transpose() * l;
      return Vec(r.data(), r.data() + r.size());
    };
    auto grad_map = [&](const Vec& xx) { return to_full(grad.sparsity_out(0), grad({xx})[0]); };
    const FdJacobian fdh = fd_jacobian(grad_map, x);
    const FdJacobian fdl = fd_jacobian(lag_grad, x);
    if (!(fdj.reliable && fdg.reliable && fdh.reliable && fdl.reliable)) {
      ++stats.skipped;
      continue;
    }
    ++accepted;
    ++stats.checked;

    // Jacobian and gradient.
    const Sparsity& jsp = jac.sparsity_out(0);
    CHECK(compare(eval_dense(jac, 0, {x}), fdj.J, &jsp) == "");
    CHECK(compare(eval_dense(grad, 0, {x}), fdg.J.transpose()) == "");
    // FD-nonzero entries are in the graph dependency pattern too.
    const Sparsity dep = f.jac_sparsity(0, 0);
    CHECK(compare(eval_dense(jac, 0, {x}), fdj.J, &dep) == "");

    // Hessian of s (lower triangle) against FD of the compiled gradient.
    const Sparsity& hsp = hess.sparsity_out(0);
    const Eigen::MatrixXd h = symmetric_from_lower(hsp, hess({x})[0]);
    const Eigen::MatrixXd fdh_sym = 0.5 * (fdh.J + fdh.J.transpose());
    const Sparsity hsym = hsp.unite(hsp.transpose());
    CHECK(compare(h, fdh.J, &hsym, 1e-5) == "");
    CHECK(compare(h, fdh_sym, nullptr, 1e-6) == "");

    // Lagrangian Hessian sigma*s + lambda^T y.
    const Sparsity& lsp = lag.sparsity_out(0);
    const Eigen::MatrixXd l = symmetric_from_lower(lsp, lag({x, {sigma}, lambda})[0]);
    const Sparsity lsym = lsp.unite(lsp.transpose());
    CHECK(compare(l, fdl.J, &lsym, 1e-5) == "");
  }
  CHECK(accepted >= 1);
}

}  // namespace

TEST_CASE("random compositions of every operation: values and derivatives match finite differences",
          "[derivatives][random]") {
  const int kSeeds = 5;
  RandomStats stats;
  for (int ki = 0; ki < kNumKinds; ++ki)
    for (int si = 0; si < kSeeds; ++si)
      check_random_function(1000u * static_cast<unsigned>(ki) + static_cast<unsigned>(si),
                            static_cast<Kind>(ki), kDepth, stats);
  INFO("checked " << stats.checked << " points, skipped " << stats.skipped << " near kinks");
  CHECK(stats.checked >= kNumKinds * kSeeds);
  CHECK(stats.skipped * 10 <= stats.checked);
}

TEST_CASE("deeper random trees", "[derivatives][random]") {
  RandomStats stats;
  for (unsigned seed = 0; seed < 24; ++seed)
    check_random_function(50000u + seed, Kind::Count, 5, stats);
  INFO("checked " << stats.checked << " points, skipped " << stats.skipped << " near kinks");
  CHECK(stats.checked >= 24);
  CHECK(stats.skipped * 5 <= stats.checked);
}

// ---- exact patterns from functions whose dependencies are known by construction ----

namespace {

struct KnownStructure {
  int n = 0;                           // total inputs (x then p)
  int nx = 0;                          // size of input x
  int m = 0;                           // outputs
  std::set<std::pair<int, int>> jac;   // (output, input) over the concatenated inputs
  std::set<std::pair<int, int>> hess;  // (r, c), r >= c, over the concatenated inputs
};

// out_i = sum_{j in S_i} phi_ij(z_j) + sum_{(j,k) in P_i} c * z_j * z_k, with z = (x, p).
// phi_ij is linear (no Hessian entry) or nonlinear (a diagonal entry).
std::pair<Function, KnownStructure> known_function(unsigned seed, int nx = 5, int np = 4, int m = 6,
                                                   unsigned density_percent = 40) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> coef(0.5, 2.0);
  KnownStructure ks;
  ks.nx = nx;
  ks.n = nx + np;
  ks.m = m;
  VectorX x = belay::sym::symbols("x", ks.nx);
  VectorX p = belay::sym::symbols("p", ks.n - ks.nx);
  auto z = [&](int j) { return j < ks.nx ? x(j) : p(j - ks.nx); };
  VectorX out(ks.m);
  Expr scalar = 0;
  for (int i = 0; i < ks.m; ++i) {
    std::vector<int> S;
    for (int j = 0; j < ks.n; ++j)
      if (rng() % 100 < density_percent) S.push_back(j);
    Expr e = 0;
    for (int j : S) {
      ks.jac.insert({i, j});
      const double c = coef(rng);
      const Expr zj = z(j);
      switch (rng() % 8) {
        case 0:
          e += c * zj;
          break;
        case 1:
          e += zj;
          break;
        case 2:
          e += c * sin(zj);
          ks.hess.insert({j, j});
          break;
        case 3:
          e += exp(c * zj);
          ks.hess.insert({j, j});
          break;
        case 4:
          e += c * sq(zj);
          ks.hess.insert({j, j});
          break;
        case 5:
          e += tanh(zj + c);
          ks.hess.insert({j, j});
          break;
        case 6:
          e += log(sq(zj) + c);
          ks.hess.insert({j, j});
          break;
        default:
          e -= c * zj;
          break;
      }
    }
    if (S.size() >= 2) {
      const int pairs = static_cast<int>(rng() % 3);
      for (int t = 0; t < pairs; ++t) {
        int j = S[rng() % S.size()], k = S[rng() % S.size()];
        if (j < k) std::swap(j, k);
        e += coef(rng) * z(j) * z(k);
        ks.hess.insert({j, k});
      }
    }
    out(i) = e;
    scalar += coef(rng) * e;
  }
  Function f("known_" + std::to_string(seed), {{"x", x}, {"p", p}}, {{"out", out}, {"s", scalar}});
  return {f, ks};
}

Sparsity pattern(int rows, int cols, const std::set<std::pair<int, int>>& s) {
  std::vector<int> r, c;
  for (auto [i, j] : s) r.push_back(i), c.push_back(j);
  return Sparsity::from_triplets(rows, cols, r, c);
}

// The part of a set with columns in [c0, c1), shifted to start at 0.
std::set<std::pair<int, int>> cols_of(const std::set<std::pair<int, int>>& s, int c0, int c1) {
  std::set<std::pair<int, int>> r;
  for (auto [i, j] : s)
    if (j >= c0 && j < c1) r.insert({i, j - c0});
  return r;
}

}  // namespace

TEST_CASE("Jacobian and Hessian patterns are exactly the structural ones",
          "[derivatives][sparsity]") {
  for (unsigned seed = 1; seed <= 8; ++seed) {
    INFO("seed " << seed);
    auto [f, ks] = known_function(seed);
    const int nx = ks.nx, np = ks.n - ks.nx;
    const auto jx = cols_of(ks.jac, 0, nx), jp = cols_of(ks.jac, nx, ks.n);

    // Dependency patterns straight from the graph.
    CHECK(f.jac_sparsity(0, 0) == pattern(ks.m, nx, jx));
    CHECK(f.jac_sparsity(0, 1) == pattern(ks.m, np, jp));
    // Jacobian Functions have exactly that pattern.
    const Function jfx = f.jacobian(0, 0), jfp = f.jacobian("out", "p");
    CHECK(jfx.sparsity_out(0) == pattern(ks.m, nx, jx));
    CHECK(jfp.sparsity_out(0) == pattern(ks.m, np, jp));
    CHECK(jfx.n_in() == 2);

    // Lagrangian Hessian w.r.t. (x, p): the known lower pattern.
    const Function lag = f.lagrangian_hessian({0, 1}, -1, 0);
    REQUIRE(lag.n_in() == 3);
    CHECK(lag.name_in(2) == "lambda");
    CHECK(lag.sparsity_out(0) == pattern(ks.n, ks.n, ks.hess));
    // With an objective whose Hessian is the same union of patterns.
    const Function lag2 = f.lagrangian_hessian({0, 1}, 1, 0);
    REQUIRE(lag2.n_in() == 4);
    CHECK(lag2.name_in(2) == "sigma");
    CHECK(lag2.name_in(3) == "lambda");
    CHECK(lag2.sparsity_out(0) == pattern(ks.n, ks.n, ks.hess));
    // Objective only.
    const Function lag3 = f.lagrangian_hessian({0, 1}, 1, -1);
    REQUIRE(lag3.n_in() == 3);
    CHECK(lag3.name_in(2) == "sigma");
    CHECK(lag3.sparsity_out(0) == pattern(ks.n, ks.n, ks.hess));

    // w.r.t. (p, x): the concatenation is in that order.
    std::set<std::pair<int, int>> hpx;
    auto remap = [&](int j) { return j >= nx ? j - nx : j + np; };
    for (auto [r, c] : ks.hess) {
      int a = remap(r), b = remap(c);
      if (a < b) std::swap(a, b);
      hpx.insert({a, b});
    }
    CHECK(f.lagrangian_hessian({1, 0}, -1, 0).sparsity_out(0) == pattern(ks.n, ks.n, hpx));

    // Single-input Hessians.
    std::set<std::pair<int, int>> hxx, hpp;
    for (auto [r, c] : ks.hess) {
      if (r < nx && c < nx) hxx.insert({r, c});
      if (r >= nx && c >= nx) hpp.insert({r - nx, c - nx});
    }
    CHECK(f.hessian(1, 0).sparsity_out(0) == pattern(nx, nx, hxx));
    CHECK(f.hessian(1, 1).sparsity_out(0) == pattern(np, np, hpp));
    CHECK(f.lagrangian_hessian({1}, -1, 0).sparsity_out(0) == pattern(np, np, hpp));

    // Values against finite differences (everything is smooth here).
    std::mt19937 prng(seed);
    const Vec x = random_vec(prng, nx), p = random_vec(prng, np), lambda = random_vec(prng, ks.m);
    const FdJacobian fdx = fd_jacobian(as_map(f, 0, 0, {x, p}), x);
    const FdJacobian fdp = fd_jacobian(as_map(f, 0, 1, {x, p}), p);
    CHECK(compare(eval_dense(jfx, 0, {x, p}), fdx.J, &jfx.sparsity_out(0)) == "");
    CHECK(compare(eval_dense(jfp, 0, {x, p}), fdp.J, &jfp.sparsity_out(0)) == "");
    // FD of lambda^T J over z = (x, p).
    auto lag_grad = [&](const Vec& zz) {
      const Vec xx(zz.begin(), zz.begin() + nx), pp(zz.begin() + nx, zz.end());
      Eigen::VectorXd l = Eigen::Map<const Eigen::VectorXd>(lambda.data(), ks.m);
      Eigen::VectorXd gx = eval_dense(jfx, 0, {xx, pp}).transpose() * l;
      Eigen::VectorXd gp = eval_dense(jfp, 0, {xx, pp}).transpose() * l;
      Vec r(gx.data(), gx.data() + gx.size());
      r.insert(r.end(), gp.data(), gp.data() + gp.size());
      return r;
    };
    Vec zpt = x;
    zpt.insert(zpt.end(), p.begin(), p.end());
    const FdJacobian fdl = fd_jacobian(lag_grad, zpt);
    const Eigen::MatrixXd l = symmetric_from_lower(lag.sparsity_out(0), lag({x, p, lambda})[0]);
    const Sparsity& lsp = lag.sparsity_out(0);
    const Sparsity lsym = lsp.unite(lsp.transpose());
    CHECK(compare(l, fdl.J, &lsym, 1e-5) == "");
  }
}

TEST_CASE("exact patterns with more than 64 inputs and outputs", "[derivatives][sparsity]") {
  // Dependency masks are 64 bits wide: patterns must stay exact across chunks.
  auto [f, ks] = known_function(99, 70, 67, 75, 3);
  const int nx = ks.nx, np = ks.n - ks.nx;
  CHECK(f.jac_sparsity(0, 0) == pattern(ks.m, nx, cols_of(ks.jac, 0, nx)));
  CHECK(f.jac_sparsity(0, 1) == pattern(ks.m, np, cols_of(ks.jac, nx, ks.n)));
  const Function jx = f.jacobian(0, 0), jp = f.jacobian(0, 1);
  CHECK(jx.sparsity_out(0) == pattern(ks.m, nx, cols_of(ks.jac, 0, nx)));
  CHECK(jp.sparsity_out(0) == pattern(ks.m, np, cols_of(ks.jac, nx, ks.n)));
  const Function lag = f.lagrangian_hessian({0, 1}, -1, 0);
  CHECK(lag.sparsity_out(0) == pattern(ks.n, ks.n, ks.hess));
  CHECK(f.lagrangian_hessian({0, 1}, 1, 0).sparsity_out(0) == pattern(ks.n, ks.n, ks.hess));
  // Values of the Jacobian w.r.t. p against finite differences.
  std::mt19937 prng(5);
  const Vec x = random_vec(prng, nx), p = random_vec(prng, np);
  const FdJacobian fdp = fd_jacobian(as_map(f, 0, 1, {x, p}), p);
  CHECK(compare(eval_dense(jp, 0, {x, p}), fdp.J, &jp.sparsity_out(0)) == "");
}

TEST_CASE("Hessian output is the lower triangle, its mirror matches the full Hessian",
          "[derivatives]") {
  VectorX x = belay::sym::symbols("x", 4);
  // A dense, asymmetric-looking coupling: every pair interacts.
  Expr f = exp(0.3 * x(0) * x(1)) + sin(x(2)) * sq(x(3)) + x(0) * x(3) * x(2) +
           log(sq(x(1)) + 1.0) * x(2) + cos(x(1) * x(3));
  Function fun("dense_hess", {{"x", x}}, {{"f", f}});
  const Function h = fun.hessian(0, 0);
  const Sparsity& sp = h.sparsity_out(0);
  CHECK(sp == Sparsity::lower(4));
  CHECK(is_lower(sp));
  const Function g = fun.gradient(0, 0);
  const Vec pt{0.3, -0.7, 1.1, 0.4};
  const FdJacobian fd = fd_jacobian([&](const Vec& v) { return g({v})[0]; }, pt);
  REQUIRE(fd.reliable);
  const Vec nz = h({pt})[0];
  REQUIRE(nz.size() == 10u);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) {
      INFO("entry " << r << "," << c);
      const int k = sp.find(std::max(r, c), std::min(r, c));
      REQUIRE(k >= 0);
      CHECK(close(nz[static_cast<std::size_t>(k)], fd.J(r, c)));
    }
  // Upper entries are never stored.
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < c; ++r) CHECK(sp.find(r, c) == -1);
  // The Lagrangian Hessian of the scalar with sigma = 2 is twice the Hessian.
  const Function lh = fun.lagrangian_hessian({0}, 0, -1);
  const Vec lnz = lh({pt, {2.0}})[0];
  REQUIRE(lh.sparsity_out(0) == sp);
  for (std::size_t k = 0; k < nz.size(); ++k) CHECK(close(lnz[k], 2.0 * nz[k], 1e-14));
}

TEST_CASE("free jacobian and gradient on expressions", "[derivatives]") {
  VectorX x = belay::sym::symbols("x", 3);
  VectorX f(2);
  f(0) = x(0) * x(1);
  f(1) = sin(x(2));
  const SparseExpr j = belay::sym::jacobian(f, x);
  CHECK(j.sparsity == Sparsity::from_triplets(2, 3, {0, 0, 1}, {0, 1, 2}));
  REQUIRE(j.nnz() == 3);
  const MatrixX jd = j.dense();
  CHECK(jd(0, 0).is_same(x(1)));
  CHECK(jd(0, 1).is_same(x(0)));
  CHECK(jd(1, 2).is_same(cos(x(2))));
  CHECK(jd(1, 0).is_zero());
  const VectorX g = belay::sym::gradient(x(0) * x(1) + x(2), x);
  REQUIRE(g.size() == 3);
  CHECK(g(0).is_same(x(1)));
  CHECK(g(1).is_same(x(0)));
  CHECK(g(2).is_one());
  // A matrix of symbols as x: column-major numbering.
  MatrixX m = belay::sym::symbols("m", 2, 2);
  const SparseExpr jm = belay::sym::jacobian(SparseExpr(Expr(m(1, 0) * 3.0)), m);
  CHECK(jm.sparsity == Sparsity::from_triplets(1, 4, {0}, {1}));
  REQUIRE(jm.nnz() == 1);
  CHECK(jm.nonzeros[0].value() == 3.0);
  // substitute
  const std::vector<Expr> sub =
      belay::sym::substitute({x(0) + x(1)}, {x(0), x(1)}, {Expr(2.0), x(2)});
  REQUIRE(sub.size() == 1);
  CHECK(sub[0].is_same(x(2) + 2.0));
}
