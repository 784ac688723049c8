#include "belay/stageqp/riccati.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "shape.hpp"
#include "small_gemm.hpp"

namespace belay::stageqp {

using Eigen::Lower;
using Eigen::MatrixXd;
using Eigen::Upper;
using Eigen::VectorXd;

namespace {
// Per-stage temporaries of factor(), shared by the stages (sized to the largest).
struct Scratch {
  // R Y + S (nv x nx), R Z (nv x nz), U1^-1 [U2 X1] (one triangular solve), C^-T T (nz x nx);
  // Y' (nx x nv) and Z' (nz x nv), for products without a transposed operand (shared, so that
  // they stay in cache: the stages' own storage is what a factorization streams through).
  MatrixXd M, RZ, Wx, YT, ZT;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> W;
};

// Eigen's matrix triangular solve takes the address of the right-hand side's first coefficient
// even when it has no columns (nx = 0 on the last stage): UBSan flags that null reference.
template <class Tri, class B>
void solve_in_place(const Tri& tri, B&& b) {
  if (b.size() > 0) tri.solveInPlace(b);
}
// The sweeps read the dynamics from the factorization's copy F = [A B P] (Step::F), not from the
// QP they are given: solve() takes only a right-hand side from it.
//
// The backward sweeps' step through the dynamics: with v = the next stage's cost-to-go vector
// (P_{k+1} b~ + p_{k+1}), r += B'v and q~ += A~'v.
template <class F, class V, class R, class Qv>
void pull_back(const F& f, const V& v, int nx1, int nx, int nu, int np, R& r, Qv& qv) {
  r.noalias() += f.middleCols(nx, nu).transpose() * v.head(nx1);
  qv.head(nx).noalias() += f.leftCols(nx).transpose() * v.head(nx1);
  qv.tail(np).noalias() += f.rightCols(np).transpose() * v.head(nx1);
  qv.tail(np) += v.tail(np);
}

// A border row (a lane's row of Work::lane_rows: its coefficients on x~ = [x; p], copied from the
// stage's G by factor()): start plus its value at (x, p), and v += a times it (the border's
// G' nu, or a lane's unit right-hand side).
template <class Row, class X, class Pv>
double row_on_xt(const Row& row, int nx, int np, const X& x, const Pv& p, double start = 0) {
  double v = start + row.head(nx).dot(x);
  if (np > 0) v += row.segment(nx, np).dot(p);
  return v;
}
template <class Row, class V>
void add_row_xt(const Row& row, int nx, int np, double a, V& v) {
  v.head(nx) += a * row.head(nx).transpose();
  if (np > 0) v.tail(np) += a * row.segment(nx, np).transpose();
}

// The forward sweeps' step: x1 (holding b, or zero) += A x + B u + P p; p carried along.
template <class F, class X1, class Xt, class U, class Xt1>
void push_forward(const F& f, const Xt& xt, const U& u, int nx, int nu, int np, X1& x1, Xt1& xt1) {
  x1.noalias() += f.leftCols(nx) * xt.head(nx);
  x1.noalias() += f.middleCols(nx, nu) * u;
  x1.noalias() += f.rightCols(np) * xt.tail(np);
  xt1.tail(np) = xt.tail(np);
}
}  // namespace

// One constrained minimization of the recursion, in v with x as a parameter:
//
//   min_v  1/2 v'R v + v'(S x + r)   s.t.  Du v + Dx x + d = 0      (m rows)
//
// A stage k has v = u_k, x = x~_k, R = R̄, S = S̄ and rows [G_k; Γ_{k+1} (B~, A~)]; the last Step
// is the stage-0 problem with v = x~_0, no x, R = P_0 and rows Γ_0.
//
// LU with complete pivoting of Du: Π_r Du Π_c = L [U1 U2; 0 0], rank rho. With ṽ = Π_c' v and
// [X1; X2] = L^-1 Π_r Dx, [d1; d2] = L^-1 Π_r d, the first rho rows fix ṽ_1 given ṽ_2 and x;
// the other m - rho rows, X2 x + d2 = 0, do not involve v (pushed back). The feasible v are
// v = Z v2 + Y x + y, Z = Π_c [-U1^-1 U2; I], Y = Π_c [-U1^-1 X1; 0], y = Π_c [-U1^-1 d1; 0].
// With the Cholesky C C' = Z'RZ, T = C^-1 Z'(R Y + S), t = C^-1 Z'(R y + r):
//   v = K x + k,  K = Y - Z C^-T T,  k = y - Z C^-T t,
// and the optimal value is 1/2 x'(..)x + (..)'x with the terms factor() and solve() add to P, p.
struct RiccatiSolver::Step {
  int nv = 0, nx = 0, mmax = 0;  // sizes of v and x, rows at most
  int m = 0, rho = 0;            // rows of this factorization, their rank in v
  MatrixXd R, S;                 // nv x nv, nv x nx
  // [Du Dx] (m x (nv + nx)), factored in place: L's multipliers below the diagonal of the first
  // rho columns, [U1 U2] in the first rho rows, L^-1 Π_r Dx in the last nx columns. Row-major,
  // since lu() works on rows (their maxima, swaps and eliminations): a factorization of the
  // jump's shape takes 11 % less time than with E column-major (bench_stageqp).
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> E;
  std::vector<int> rp, cp;  // row i of E is row rp[i] of [Du Dx]; column j is v[cp[j]]
  MatrixXd Z, Y, C, T, K;   // nv x nz, nv x nx, nz x nz (lower), nz x nx, nv x nx
  VectorXd r, d, dt, y, w, t, kv, gv, z, mu;  // right-hand-side pieces (nv or mmax)
  VectorXd rs;       // row scales: row i of [Du Dx] enters the LU divided by its largest entry
  VectorXd up, own;  // lu()'s row maxima of the remaining control part and of the state part
  VectorXd cw;       // lu()'s column weights 1/sqrt(R_jj), permuted with the columns
  VectorXd sc_rows;  // lu()'s best weighted score per row (scratch)
  Eigen::RowVectorXd sc_cols;          // and per column of the best row
  int bad_pivot = -1;                  // cholesky(): the pivot that failed,
  double bad_value = 0, bad_diag = 0;  // its value after elimination and its diagonal entry before

  // Stage data (unused by the stage-0 problem): cost-to-go V(x~) = 1/2 x~'P x~ + pv'x~ on the
  // pushed rows Γ x~ + γ = 0 (Γ = the last rows of E's x part, γ = the last entries of dt).
  MatrixXd P;
  VectorXd pv, xt, u, eta;  // eta: the multipliers of the pushed rows
  // [A B P] of the factored QP: solve() reads only the right-hand side of the QP it is given
  // (iterative refinement passes residuals in a QP whose matrices are not set).
  MatrixXd F;
  VectorXd hb;  // solve(): the border rows' G' nu on x~ (their stage's addition to h)

  void size(int nv_, int nx_, int mmax_) {
    nv = nv_, nx = nx_, mmax = mmax_;
    R = MatrixXd::Zero(nv, nv);
    S = MatrixXd::Zero(nv, nx);
    // At least one entry of storage: Eigen forms blocks of an empty matrix by offsetting its
    // null data pointer, which UBSan reports (every block of E is taken with explicit sizes).
    E = MatrixXd::Zero(std::max(mmax, 1), std::max(nv + nx, 1));
    rp.assign(static_cast<std::size_t>(mmax), 0);
    cp.assign(static_cast<std::size_t>(nv), 0);
    Z = MatrixXd::Zero(nv, nv);
    Y = MatrixXd::Zero(nv, nx);
    C = MatrixXd::Zero(nv, nv);
    T = MatrixXd::Zero(nv, nx);
    K = MatrixXd::Zero(nv, nx);
    for (VectorXd* v : {&r, &y, &w, &t, &kv, &gv}) *v = VectorXd::Zero(nv);
    for (VectorXd* v : {&d, &dt, &z, &mu}) *v = VectorXd::Zero(mmax);
    rs = VectorXd::Ones(mmax);
    up = VectorXd::Zero(mmax);
    own = VectorXd::Zero(mmax);
    cw = VectorXd::Ones(nv);
    sc_rows = VectorXd::Zero(mmax);
    sc_cols = Eigen::RowVectorXd::Zero(nv);
  }
  int nz() const { return nv - rho; }
  int pushed() const { return m - rho; }
  // The pushed rows Γ (pushed() x nx) and their constant γ (after solve()'s rhs()).
  auto gamma_rows() const { return E.block(rho, nv, m - rho, nx); }
  auto gamma_rhs() const { return dt.segment(rho, m - rho); }

  // LU with complete pivoting of the first nv columns of E's first m rows; the row operations
  // carry the x columns along. A row whose remaining control part is at most rank_tol times its
  // own largest entry (controls or states) has no rank in u: it goes below the others, out of
  // further eliminations, and is pushed back. Relative to the row itself, not to the largest
  // entry of the stack: rows pushed back through several stages differ in scale by orders of
  // magnitude, and a global threshold would drop real control parts of the small ones. Below
  // 1e-14 times the largest entry a pivot is round-off in any case (the only test where no state
  // columns are left, at the first stage).
  void lu(double rank_tol, double threshold) {
    const int nc = nv + nx;
    // Equilibrate the rows, so that rank_tol does not depend on the rows' units; the right-hand
    // side and the multipliers are scaled alike (rhs(), multipliers()).
    for (int i = 0; i < m; ++i) {
      const double a = nc > 0 ? E.row(i).head(nc).cwiseAbs().maxCoeff() : 0.0;
      rs(i) = a > 0 && std::isfinite(a) ? 1.0 / a : 1.0;
      E.row(i).head(nc) *= rs(i);
    }
    for (int i = 0; i < m; ++i) rp[static_cast<std::size_t>(i)] = i;
    for (int j = 0; j < nv; ++j) cp[static_cast<std::size_t>(j)] = j;
    rho = 0;
    if (m == 0 || nv == 0) return;
    // Column weights 1/sqrt(R_jj) (1 where R_jj is not positive), in E's column order.
    for (int j = 0; j < nv; ++j) {
      const double rjj = R(j, j);
      cw(j) = rjj > 0 && std::isfinite(rjj) ? 1.0 / std::sqrt(rjj) : 1.0;
    }
    // The entry of rows j..mact-1, columns j..nv-1 of at least threshold * piv (piv: the
    // largest magnitude there) with the largest |entry| * cw. Branch-free, so that it
    // vectorizes: an entry's eligibility is clamp((|e| - lim) * big + 1, 0, 1), which is 1 from
    // lim on (the largest entry always) and 0 up to lim (1 - 1e-12); first the rows' best
    // scores, then the best row's column (the first in row and column order holding the best
    // score).
    auto choose = [&](int j, int mact, double piv, Eigen::Index& pi, Eigen::Index& pc) {
      const double lim = threshold * piv, big = 1e12 / lim;
      const int nr = mact - j, ncv = nv - j;
      const auto wts = cw.segment(j, ncv).transpose().array();
      auto score = [&](const auto& a) {
        return a * ((a - lim) * big + 1.0).min(1.0).max(0.0);  // times the weights below
      };
      auto best = sc_rows.head(nr);
      auto row = sc_cols.head(ncv);
      auto find = [&](double top) {  // the column of pi's row holding top
        for (pc = 0; pc < ncv && row(pc) != top; ++pc) {
        }
        return pc < ncv;
      };
      // Usually the largest weighted entry is eligible itself: then one pass of three
      // operations an entry finds it.
      best = (E.block(j, j, nr, ncv).array().abs().rowwise() * wts).rowwise().maxCoeff();
      double top = best.maxCoeff(&pi);
      if (!(top > 0)) return false;
      row = (E.row(j + pi).segment(j, ncv).array().abs() * wts).matrix();
      if (!find(top)) return false;  // not finite
      if (!(std::abs(E(j + pi, j + pc)) >= lim)) {
        best = (score(E.block(j, j, nr, ncv).array().abs()).rowwise() * wts).rowwise().maxCoeff();
        top = best.maxCoeff(&pi);
        if (!(top > 0)) return false;
        row = (score(E.row(j + pi).segment(j, ncv).array().abs()) * wts).matrix();
        if (!find(top)) return false;  // not reached: the row's maximum is one of its entries
      }
      pi += j, pc += j;
      return true;
    };
    const double floor = 1e-14 * E.topLeftCorner(m, nc).cwiseAbs().maxCoeff();
    int mact = m;  // rows j..mact-1 are candidates, mact..m-1 have no rank in u
    auto swap_rows = [&](int a, int b) {
      E.row(a).head(nc).swap(E.row(b).head(nc));
      std::swap(rp[static_cast<std::size_t>(a)], rp[static_cast<std::size_t>(b)]);
    };
    for (int j = 0; j < std::min(mact, nv); ++j) {
      if (nx > 0) {
        // The rows' maxima of the remaining control part and of the state part (contiguous:
        // E is row-major).
        const int nr = mact - j;
        up.segment(j, nr) = E.block(j, j, nr, nv - j).cwiseAbs().rowwise().maxCoeff();
        own.segment(j, nr) = E.block(j, nv, nr, nx).cwiseAbs().rowwise().maxCoeff();
        for (int i = j; i < mact;) {
          if (up(i) > rank_tol * std::max(up(i), own(i))) {
            ++i;
            continue;
          }
          --mact;
          if (i != mact) {
            swap_rows(i, mact);
            std::swap(up(i), up(mact));
            std::swap(own(i), own(mact));
          }
        }
        if (j >= mact) break;
      }
      Eigen::Index pi = 0, pc = 0;
      double piv = 0;
      if (nx > 0) {
        piv = up.segment(j, mact - j).maxCoeff();  // from the row maxima
      } else {
        piv = E.block(j, j, mact - j, nv - j).cwiseAbs().maxCoeff();
      }
      if (!(piv > floor)) break;  // (also when not finite)
      if (!choose(j, mact, piv, pi, pc)) break;
      if (pi != j) swap_rows(j, static_cast<int>(pi));
      if (pc != j) {
        E.col(j).head(m).swap(E.col(pc).head(m));
        std::swap(cp[static_cast<std::size_t>(j)], cp[static_cast<std::size_t>(pc)]);
        std::swap(cw(j), cw(pc));
      }
      const int below = mact - j - 1;
      E.col(j).segment(j + 1, below) /= E(j, j);
      E.block(j + 1, j + 1, below, nc - j - 1).noalias() -=
          E.col(j).segment(j + 1, below) * E.row(j).segment(j + 1, nc - j - 1);
      // The rows set aside take no part: their multiplier in this column is zero.
      E.col(j).segment(mact, m - mact).setZero();
      ++rho;
    }
  }

  // After lu(): a row left with nothing in u or x is a combination of the pivot rows (dependent
  // rows). Pushed back, its round-off would be equilibrated into a random row of size 1 at the
  // stage before and pass every later test; it is caught here instead. The rows entered lu()
  // with their largest entry 1, so this is relative to the row's own size.
  bool has_null_row() const {
    const int nc = nv + nx;
    if (rho < m && rho == nc) return true;  // rows left over with no column left at all
    for (int i = rho; i < m; ++i)
      if (!(E.row(i).segment(rho, nc - rho).cwiseAbs().maxCoeff() > 1e-13)) return true;
    return false;
  }

  // In-place Cholesky of the lower triangle of C's leading n x n block; false on a pivot j
  // (from 0) <= pivot_tol * (j + 1) * (its own diagonal entry before elimination): the j-th
  // pivot is that entry less j squares, and its round-off grows with j (Higham, Accuracy and
  // Stability of Numerical Algorithms, 2nd ed., Thm. 10.3). Relative to its own entry, not
  // to the largest: near the end of a solve the barrier terms of nearly active bounds make some
  // diagonal entries 1e10 times the others, and those rows say nothing about the rest.
  bool cholesky(int n, double pivot_tol) {
    if (n == 0) return true;
    for (int j = 0; j < n; ++j) {
      const double orig = C(j, j);
      if (j > 0)
        C.col(j).segment(j, n - j).noalias() -=
            C.block(j, 0, n - j, j) * C.row(j).head(j).transpose();
      const double djj = C(j, j);
      if (!(djj > pivot_tol * (j + 1) * std::abs(orig)) || !(djj > 0)) {
        bad_pivot = j, bad_value = djj, bad_diag = orig;  // for the failure's notes
        return false;
      }
      const double s = std::sqrt(djj);
      C(j, j) = s;
      C.col(j).segment(j + 1, n - j - 1) /= s;
    }
    return true;
  }

  // Z, Y and the Cholesky of the reduced Hessian Z'RZ; false if that is not positive definite.
  bool reduce(double pivot_tol, Scratch& sc) {
    const int nzv = nz();
    if (rho == 0) {
      C.topLeftCorner(nv, nv) = R;
      return cholesky(nv, pivot_tol);
    }
    // W = U1^-1 [U2 X1] ([U2 X1] are E's columns after U1) by back substitution on whole rows,
    // row-major like E: at these sizes (rho ~ 20, 40 columns) a row operation per entry of U1
    // is several times faster than Eigen's blocked triangular solve.
    const int nw = nzv + nx;
    auto W = sc.W.topLeftCorner(rho, nw);
    W = E.block(0, rho, rho, nw);
    for (int i = rho - 1; i >= 0; --i) {
      auto wi = W.row(i);
      for (int j = i + 1; j < rho; ++j) wi -= E(i, j) * W.row(j);
      wi /= E(i, i);
    }
    const auto W2 = W.leftCols(nzv);
    const auto W1 = W.rightCols(nx);
    auto YT = sc.YT.topLeftCorner(nx, nv);
    auto ZT = sc.ZT.topLeftCorner(nzv, nv);
    for (int j = 0; j < nv; ++j) {
      const int row = cp[static_cast<std::size_t>(j)];
      // (Y has no columns in the stage-0 problem: a row of an empty matrix offsets its null
      // data pointer, which clang's UBSan reports.)
      if (j < rho) {
        Z.row(row).head(nzv) = -W2.row(j);
        ZT.col(row).head(nzv) = Z.row(row).head(nzv).transpose();
        if (nx > 0) {
          Y.row(row) = -W1.row(j);
          YT.col(row) = Y.row(row).transpose();
        }
      } else {
        Z.row(row).head(nzv).setZero();
        Z(row, j - rho) = 1.0;
        ZT.col(row).head(nzv).setZero();
        ZT(j - rho, row) = 1.0;
        if (nx > 0) Y.row(row).setZero(), YT.col(row).setZero();
      }
    }
    auto RZ = sc.RZ.topLeftCorner(nv, nzv);
    detail::gemm(RZ, R, Z.leftCols(nzv), false);
    detail::gemm(C.topLeftCorner(nzv, nzv), ZT, RZ, false);
    return cholesky(nzv, pivot_tol);
  }

  // T and the gain K (after reduce()); sc.M keeps R Y + S for P's update.
  void gains(Scratch& sc) {
    const int nzv = nz();
    auto Tz = T.topRows(nzv);
    if (rho == 0) {
      Tz = S;
    } else {
      auto M = sc.M.topLeftCorner(nv, nx);
      M = S;
      detail::gemm(M, R, Y, true);
      detail::gemm(Tz, sc.ZT.topLeftCorner(nzv, nv), M, false);
    }
    const auto Cz = C.topLeftCorner(nzv, nzv).triangularView<Lower>();
    solve_in_place(Cz, Tz);
    auto tmp = sc.Wx.topLeftCorner(nzv, nx);
    tmp = Tz;
    solve_in_place(Cz.transpose(), tmp);
    if (rho == 0) {
      K = -tmp;
    } else {
      K = Y;
      tmp = -tmp;
      detail::gemm(K, Z.leftCols(nzv), tmp, true);
    }
  }

  // From r and d (first m entries): dt = L^-1 Π_r d, y, w = R y + r, t, kv.
  void rhs() {
    for (int i = 0; i < m; ++i) {
      const auto ri = rp[static_cast<std::size_t>(i)];
      dt(i) = d(ri) * rs(ri);
    }
    for (int j = 0; j < rho; ++j)
      dt.segment(j + 1, m - j - 1) -= E.col(j).segment(j + 1, m - j - 1) * dt(j);
    const int nzv = nz();
    auto tz = t.head(nzv);
    if (rho == 0) {
      w = r;
      tz = w;
    } else {
      auto y1 = gv.head(rho);
      y1 = -dt.head(rho);
      E.topLeftCorner(rho, rho).triangularView<Upper>().solveInPlace(y1);
      y.setZero();
      for (int j = 0; j < rho; ++j) y(cp[static_cast<std::size_t>(j)]) = y1(j);
      w = r;
      w.noalias() += R * y;
      tz.noalias() = Z.leftCols(nzv).transpose() * w;
    }
    const auto Cz = C.topLeftCorner(nzv, nzv).triangularView<Lower>();
    Cz.solveInPlace(tz);
    auto tmp = gv.head(nzv);
    tmp = tz;
    Cz.transpose().solveInPlace(tmp);
    if (rho == 0) {
      kv = -tmp;
    } else {
      kv = y;
      kv.noalias() -= Z.leftCols(nzv) * tmp;
    }
  }

  // After rhs(): the cost-to-go's vector pv = q + Y'w + S'y - T't, from the stage's own q~ (and
  // what the stage after it contributes).
  template <class Q>
  void value_vector(const Q& qv) {
    pv = qv;
    if (rho > 0) {
      pv.noalias() += Y.transpose() * w;
      pv.noalias() += S.transpose() * y;
    }
    pv.noalias() -= T.topRows(nz()).transpose() * t.head(nz());
  }

  // The rows' multipliers mu (m) at the solution v, x, given mu2 = the pushed rows' multipliers:
  // U1' mu1 = -(Π_c'(R v + S x + r))_1, mu = Π_r' L^-T [mu1; mu2].
  template <class V, class X, class Mu2>
  void multipliers(const V& v, const X& x, const Mu2& mu2) {
    gv = r;
    gv.noalias() += R * v;
    if (nx > 0) gv.noalias() += S * x;
    for (int j = 0; j < rho; ++j) z(j) = -gv(cp[static_cast<std::size_t>(j)]);
    E.topLeftCorner(rho, rho).triangularView<Upper>().transpose().solveInPlace(z.head(rho));
    z.segment(rho, m - rho) = mu2;
    for (int i = rho - 1; i >= 0; --i)
      z(i) -= E.col(i).segment(i + 1, m - i - 1).dot(z.segment(i + 1, m - i - 1));
    for (int i = 0; i < m; ++i) {
      const auto ri = rp[static_cast<std::size_t>(i)];
      mu(ri) = z(i) * rs(ri);
    }
  }
};

// Temporaries of factor() and solve(), sized to the largest stage.
struct RiccatiSolver::Work {
  // [B~ A~] (nx~_{k+1} x (nu + nx~_k)), its transpose, P [B~ A~], Q̄, and Y'N (P's update).
  MatrixXd BA, BAT, PBA, Q, X;
  VectorXd q, v;
  Scratch sc;
  // The border (the last stage's rows, weak state rows): S = C' dw/dnu over its lanes, the
  // Cholesky of -S (in `schur`'s C), and nu.
  MatrixXd SK;
  MatrixXd lane_rows;  // each lane's row coefficients on x~ = [x; p], copied by factor()
  Step schur;
  VectorXd nuK;
  VectorXd sel;    // select_border()'s products of a row with the stage before's A and B
  MatrixXd basis;  // select_border(): an orthonormal basis of the stage before's state rows
  // border_sweeps(): per lane (one per border row) the cost-to-go's vector and the pushed rows'
  // right-hand side of the stage after (pv, dt: `n` the one read, `c` the one written), the
  // states of the stage (xt), and per stage the feedforward terms (kv).
  MatrixXd pv_n, pv_c, dt_n, dt_c, xt;
  std::vector<MatrixXd> kv;
};

RiccatiSolver::RiccatiSolver(const StageQp& shape, RiccatiOptions options)
    : RiccatiSolver(shape.all_dims(), shape.np(), options) {}

RiccatiSolver::RiccatiSolver(std::vector<StageDims> dims, int np, RiccatiOptions options)
    : opt_(options), dims_(std::move(dims)), np_(np), w_(std::make_unique<Work>()) {
  StageQp check(dims_, np_);  // validates the dims with StageQp's messages
  if (!(opt_.rank_tol >= 0) || !(opt_.pivot_tol >= 0))
    throw std::invalid_argument("RiccatiSolver: rank_tol and pivot_tol must be >= 0");
  if (!(opt_.lu_pivot_threshold > 0 && opt_.lu_pivot_threshold <= 1))
    throw std::invalid_argument("RiccatiSolver: lu_pivot_threshold must be in (0, 1]");
  const int n = static_cast<int>(dims_.size());
  st_.resize(static_cast<std::size_t>(n) + 1);
  int mx = 0, mu = 0;
  for (int k = 0; k < n; ++k) {
    const StageDims& d = dims_[static_cast<std::size_t>(k)];
    const int nxt = d.nx + np_;
    const int nxt1 = k + 1 < n ? dims_[static_cast<std::size_t>(k) + 1].nx + np_ : 0;
    Step& s = st_[static_cast<std::size_t>(k)];
    s.size(d.nu, nxt, d.ng + nxt1);
    s.P = MatrixXd::Zero(nxt, nxt);
    s.pv = VectorXd::Zero(nxt);
    s.xt = VectorXd::Zero(nxt);
    s.u = VectorXd::Zero(d.nu);
    s.eta = VectorXd::Zero(nxt);
    s.hb = VectorXd::Zero(nxt);
    s.F = MatrixXd::Zero(nxt1 > 0 ? nxt1 - np_ : 0, d.nx + d.nu + np_);
    mx = std::max(mx, nxt);
    mu = std::max(mu, d.nu);
  }
  const int nxt0 = dims_[0].nx + np_;
  st_.back().size(nxt0, 0, nxt0);
  Work& w = *w_;
  w.BA = MatrixXd::Zero(std::max(mx, 1), mu + mx + 1);
  w.BAT = MatrixXd::Zero(mu + mx + 1, std::max(mx, 1));
  w.PBA = MatrixXd::Zero(std::max(mx, 1), mu + mx + 1);
  w.X = MatrixXd::Zero(std::max(mx, 1), std::max(mx, 1));
  w.Q = MatrixXd::Zero(mx, mx);
  w.q = VectorXd::Zero(mx);
  w.v = VectorXd::Zero(mx);
  const int nvmax = std::max(mu, nxt0);
  w.sc.M = MatrixXd::Zero(nvmax, mx);
  w.sc.RZ = MatrixXd::Zero(nvmax, nvmax);
  w.sc.W = MatrixXd::Zero(nvmax, nvmax + mx);
  w.sc.YT = MatrixXd::Zero(std::max(mx, 1), nvmax);
  w.sc.ZT = MatrixXd::Zero(nvmax, nvmax);
  w.sc.Wx = MatrixXd::Zero(nvmax, mx);
  const StageDims& last = dims_.back();
  // The border's lanes: the last stage's rows and, if weak_row_tol is on at construction, up to
  // max_weak_rows weak rows.
  int interior = 0;
  for (int k = 1; k + 1 < n; ++k) interior += dims_[static_cast<std::size_t>(k)].ng;
  max_lanes_ =
      last.ng + (opt_.weak_row_tol > 0 ? std::min(std::max(opt_.max_weak_rows, 0), interior) : 0);
  const int L = max_lanes_;
  w.SK = MatrixXd::Zero(L, L);
  w.schur.size(L, 0, 0);
  w.nuK = VectorXd::Zero(L);
  w.lane_rows = MatrixXd::Zero(L, std::max(mx, 1));
  w.sel = VectorXd::Zero(std::max(std::max(mx, mu), 1));
  int ngmax = 1;
  for (const StageDims& d : dims_) ngmax = std::max(ngmax, d.ng);
  w.basis = MatrixXd::Zero(std::min(ngmax, std::max(mx, 1)), std::max(mx, 1));
  int mmax = 0;
  for (const Step& s : st_) mmax = std::max(mmax, s.mmax);
  for (MatrixXd* m : {&w.pv_n, &w.pv_c, &w.xt}) *m = MatrixXd::Zero(mx, L);
  for (MatrixXd* m : {&w.dt_n, &w.dt_c}) *m = MatrixXd::Zero(mmax, L);
  w.kv.resize(st_.size());
  for (std::size_t k = 0; k < st_.size(); ++k) w.kv[k] = MatrixXd::Zero(st_[k].nv, L);
  lane_.reserve(static_cast<std::size_t>(L));
  bmask_.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    bmask_[static_cast<std::size_t>(k)].assign(
        static_cast<std::size_t>(dims_[static_cast<std::size_t>(k)].ng), 0);
  nb_.assign(static_cast<std::size_t>(n), 0);
}

RiccatiSolver::~RiccatiSolver() = default;
RiccatiSolver::RiccatiSolver(RiccatiSolver&&) noexcept = default;
RiccatiSolver& RiccatiSolver::operator=(RiccatiSolver&&) noexcept = default;

int RiccatiSolver::control_rank(int k) const {
  if (k < 0 || k >= static_cast<int>(dims_.size()))
    throw std::out_of_range("RiccatiSolver::control_rank: no stage " + std::to_string(k));
  return st_[static_cast<std::size_t>(k)].rho;
}

int RiccatiSolver::pushed_rows(int k) const {
  if (k < 0 || k >= static_cast<int>(dims_.size()))
    throw std::out_of_range("RiccatiSolver::pushed_rows: no stage " + std::to_string(k));
  return st_[static_cast<std::size_t>(k)].pushed();
}

FactorInfo RiccatiSolver::fail(Inertia what, int k, const char* why) {
  FactorInfo info;
  info.inertia = what;
  info.stage = k;
  const int n = std::snprintf(notes_.data(), notes_.size(), "riccati: stage %d: %s", k, why);
  info.notes = std::string_view(notes_.data(),
                                static_cast<std::size_t>(std::clamp<int>(n, 0, notes_.size() - 1)));
  return info;
}

int RiccatiSolver::select_border(const StageQp& qp) {
  Work& w = *w_;
  const int K = static_cast<int>(dims_.size()) - 1;
  lane_.clear();
  for (int k = 0; k <= K; ++k) {
    std::fill(bmask_[static_cast<std::size_t>(k)].begin(),
              bmask_[static_cast<std::size_t>(k)].end(), 0);
    nb_[static_cast<std::size_t>(k)] = 0;
  }
  auto add = [&](int k, int i) {
    lane_.push_back({k, i});
    bmask_[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] = 1;
    ++nb_[static_cast<std::size_t>(k)];
  };
  const int ngK = dims_.back().ng;
  if (opt_.border_last_rows)
    for (int i = 0; i < ngK; ++i) add(K, i);
  if (!(opt_.weak_row_tol > 0)) return static_cast<int>(lane_.size());
  // At most max_weak_rows, and what the buffers were sized for.
  const int weak_cap = std::min(std::max(opt_.max_weak_rows, 0), max_lanes_ - ngK);
  const int np = np_;
  // An orthonormal basis of a stage's state rows (their x parts), by modified Gram-Schmidt into
  // the work's rows; rows that add less than 1e-6 of their norm are dropped.
  auto state_row_basis = [&](const QpStage& q, const StageDims& d) {
    int nb = 0;
    for (int r = 0; r < d.ng && nb < d.nx; ++r) {
      if (d.nu > 0 && !q.G.row(r).segment(d.nx, d.nu).isZero(0)) continue;
      auto v = w.basis.row(nb).head(d.nx);
      v = q.G.row(r).head(d.nx);
      const double n0 = v.norm();
      if (!(n0 > 0) || !std::isfinite(n0)) continue;
      for (int b = 0; b < nb; ++b)
        v -= v.dot(w.basis.row(b).head(d.nx)) * w.basis.row(b).head(d.nx);
      const double n1 = v.norm();
      if (n1 > 1e-6 * n0) {
        v /= n1;
        ++nb;
      }
    }
    return nb;
  };
  int basis_stage = -1, nbasis = 0;
  for (int k = 1; k < K; ++k) {
    const StageDims& d = dims_[static_cast<std::size_t>(k)];
    const StageDims& dm = dims_[static_cast<std::size_t>(k) - 1];
    const QpStage& q = qp[k];
    const QpStage& qm = qp[k - 1];
    for (int i = 0; i < d.ng && static_cast<int>(lane_.size()) - nb_.back() < weak_cap; ++i) {
      if (d.nu > 0 && !q.G.row(i).segment(d.nx, d.nu).isZero(0)) continue;  // a control part
      if (np > 0 && !q.G.row(i).tail(np).isZero(0)) continue;  // on p as well: not a state row
      const auto gx = q.G.row(i).head(d.nx);
      // How strongly the controls of stage k-1 reach it, against its states.
      auto vb = w.sel.head(dm.nu);
      vb.noalias() = qm.B.transpose() * gx.transpose();
      const double wb = dm.nu > 0 ? vb.cwiseAbs().maxCoeff() : 0.0;
      auto va = w.sel.head(dm.nx);
      va.noalias() = qm.A.transpose() * gx.transpose();
      const double wa = dm.nx > 0 ? va.cwiseAbs().maxCoeff() : 0.0;
      if (!(wb > 0) || !(wb <= opt_.weak_row_tol * wa)) continue;
      // Not new: (nearly) in the span of stage k-1's state rows.
      if (basis_stage != k - 1) {
        nbasis = state_row_basis(qm, dm);
        basis_stage = k - 1;
      }
      bool covered = false;
      if (dm.nx == d.nx && nbasis > 0) {
        auto r = w.sel.head(d.nx);
        r = gx.transpose();
        for (int b = 0; b < nbasis; ++b)
          r -= r.dot(w.basis.row(b).head(d.nx)) * w.basis.row(b).head(d.nx).transpose();
        covered = r.squaredNorm() < 0.02 * gx.squaredNorm();
      }
      if (!covered) add(k, i);
    }
  }
  return static_cast<int>(lane_.size());
}

FactorInfo RiccatiSolver::factor(const StageQp& qp) {
  detail::check_shape("RiccatiSolver::factor", qp, dims_, np_);
  factored_ = false;
  border_ = border_terminal_ = 0;
  const int lanes = select_border(qp);
  const bool border = lanes > 0;
  // What solve() needs of the matrices: the dynamics and the border rows' coefficients.
  for (int k = 0; k + 1 < static_cast<int>(dims_.size()); ++k) {
    const StageDims& d = dims_[static_cast<std::size_t>(k)];
    const QpStage& q = qp[k];
    MatrixXd& F = st_[static_cast<std::size_t>(k)].F;
    F.leftCols(d.nx) = q.A;
    F.middleCols(d.nx, d.nu) = q.B;
    F.rightCols(np_) = q.P;
  }
  for (int l = 0; l < lanes; ++l) {
    const auto [k, i] = lane_[static_cast<std::size_t>(l)];
    const int nx = dims_[static_cast<std::size_t>(k)].nx;
    w_->lane_rows.row(l).head(nx) = qp[k].G.row(i).head(nx);
    w_->lane_rows.row(l).segment(nx, np_) = qp[k].G.row(i).tail(np_);
  }
  if (std::exchange(expect_wrong_, false) && border) {
    // Negative curvature found with every row in the recursion is the full matrix's inertia.
    const FactorInfo info = recursion(qp, false);
    if (info.inertia == Inertia::not_positive_definite) return info;
  }
  if (border && recursion(qp, true).inertia == Inertia::correct) {
    // S from the lanes' homogeneous solutions (h = C' e_l and no other right-hand side).
    Work& w = *w_;
    factored_ = true;
    border_sweeps();
    // -S is symmetric positive semidefinite: definite unless the rows are dependent on the
    // dynamics and the other rows (then the pushed-back recursion below says so).
    auto SK = w.SK.topLeftCorner(lanes, lanes);
    auto C = w.schur.C.topLeftCorner(lanes, lanes);
    C = -0.5 * (SK + SK.transpose());
    if (w.schur.cholesky(lanes, opt_.pivot_tol)) {
      border_ = lanes;
      border_terminal_ = nb_.back();
      return {};
    }
    factored_ = false;
  }
  const FactorInfo info = recursion(qp, false);
  factored_ = info.inertia == Inertia::correct;
  return info;
}

FactorInfo RiccatiSolver::recursion(const StageQp& qp, bool border) {
  Work& w = *w_;
  const int np = np_;
  const int K = static_cast<int>(dims_.size()) - 1;
  for (int k = K; k >= 0; --k) {
    Step& s = st_[static_cast<std::size_t>(k)];
    const StageDims& d = dims_[static_cast<std::size_t>(k)];
    const QpStage& q = qp[k];
    const int nx = d.nx, nu = d.nu, ng = d.ng, nxt = nx + np;
    // The stage's own blocks in the x~ = [x; p], u ordering.
    auto Q = w.Q.topLeftCorner(nxt, nxt);
    Q.topLeftCorner(nx, nx) = q.H.topLeftCorner(nx, nx);
    Q.topRightCorner(nx, np) = q.H.block(0, nx + nu, nx, np);
    Q.bottomLeftCorner(np, nx) = q.H.block(nx + nu, 0, np, nx);
    Q.bottomRightCorner(np, np) = q.H.bottomRightCorner(np, np);
    s.R = q.H.block(nx, nx, nu, nu);
    s.S.leftCols(nx) = q.H.block(nx, 0, nu, nx);
    s.S.rightCols(np) = q.H.block(nx, nx + nu, nu, np);
    const int nbk = border ? nb_[static_cast<std::size_t>(k)] : 0;
    const int own = ng - nbk;  // the border's rows stay out
    if (nbk == 0) {
      s.E.block(0, 0, ng, nu) = q.G.middleCols(nx, nu);
      s.E.block(0, nu, ng, nx) = q.G.leftCols(nx);
      s.E.block(0, nu + nx, ng, np) = q.G.rightCols(np);
    } else {
      const std::vector<char>& mask = bmask_[static_cast<std::size_t>(k)];
      for (int r = 0, j = 0; r < ng; ++r) {
        if (mask[static_cast<std::size_t>(r)]) continue;
        s.E.row(j).head(nu) = q.G.row(r).segment(nx, nu);
        s.E.row(j).segment(nu, nx) = q.G.row(r).head(nx);
        s.E.row(j).segment(nu + nx, np) = q.G.row(r).tail(np);
        ++j;
      }
    }
    s.m = own;
    if (k < K) {
      const Step& n = st_[static_cast<std::size_t>(k) + 1];
      const int nx1 = dims_[static_cast<std::size_t>(k) + 1].nx, nxt1 = nx1 + np;
      // [B~ A~] with A~ = [A P; 0 I], B~ = [B; 0]; R̄ += B~'P B~, S̄ += B~'P A~, Q̄ += A~'P A~ as
      // products of its transpose (small_gemm takes no transposed operand). Q̄'s upper triangle
      // is never read (P_k's lower triangle is what is kept).
      auto BA = w.BA.topLeftCorner(nxt1, nu + nxt);
      BA.topLeftCorner(nx1, nu) = q.B;
      BA.block(0, nu, nx1, nx) = q.A;
      if (np > 0) {
        BA.block(0, nu + nx, nx1, np) = q.P;
        BA.bottomRows(np).setZero();
        BA.bottomRightCorner(np, np).setIdentity();
      }
      auto BAT = w.BAT.topLeftCorner(nu + nxt, nxt1);
      BAT = BA.transpose();
      auto PBA = w.PBA.topLeftCorner(nxt1, nu + nxt);
      detail::gemm(PBA, n.P, BA, false);
      detail::gemm(s.R, BAT.topRows(nu), PBA.leftCols(nu), true);
      detail::gemm(s.S, BAT.topRows(nu), PBA.rightCols(nxt), true);
      detail::gemm(Q, BAT.bottomRows(nxt), PBA.rightCols(nxt), true);
      const int ngam = n.pushed();
      s.E.block(own, 0, ngam, nu + nxt).noalias() = n.gamma_rows() * BA;
      s.m += ngam;
    }
    s.lu(opt_.rank_tol, opt_.lu_pivot_threshold);
    if (s.has_null_row())
      return fail(Inertia::rank_deficient, k,
                  "its rows, with those pushed back to it, are linearly dependent");
    if (s.pushed() > nxt)
      return fail(Inertia::rank_deficient, k,
                  "more rows without rank in u are pushed back than the stage has states");
    if (!s.reduce(opt_.pivot_tol, w.sc)) {
      // How far from positive definite: the failing pivot against its own diagonal entry
      // (round-off or real negative curvature).
      char why[120];
      std::snprintf(why, sizeof why,
                    "the Hessian of the free controls is not positive definite (pivot %d of %d: "
                    "%.2e, its diagonal %.2e)",
                    s.bad_pivot + 1, s.nz(), s.bad_value, s.bad_diag);
      return fail(Inertia::not_positive_definite, k, why);
    }
    s.gains(w.sc);
    // P_k = Q̄ + Y'M + S̄'Y - T'T (the Y terms vanish when no control is fixed); lower triangle.
    // With N = (M + S̄)/2 = S̄ + R̄Y/2 the Y terms are X + X' with X = Y'N: one product.
    s.P = Q;
    if (s.rho > 0 && nxt > 0) {
      auto N = w.sc.M.topLeftCorner(s.nv, nxt);
      N = 0.5 * (N + s.S);
      auto X = w.X.topLeftCorner(nxt, nxt);
      detail::gemm(X, w.sc.YT.topLeftCorner(nxt, s.nv), N, false);
      for (int j = 0; j < nxt; ++j)
        for (int i = j; i < nxt; ++i) s.P(i, j) += X(i, j) + X(j, i);
    }
    // (Eigen's rank update divides by its inner size: skip it when every control is fixed.)
    if (s.nz() > 0 && nxt > 0)
      s.P.selfadjointView<Lower>().rankUpdate(s.T.topRows(s.nz()).transpose(), -1.0);
    for (int j = 1; j < nxt; ++j)
      for (int i = 0; i < j; ++i) s.P(i, j) = s.P(j, i);
  }
  // Stage 0's rows left on x~_0.
  Step& s0 = st_.back();
  const Step& first = st_[0];
  s0.R = first.P;
  s0.m = first.pushed();
  s0.E.topLeftCorner(s0.m, s0.nv) = first.gamma_rows();
  s0.lu(opt_.rank_tol, opt_.lu_pivot_threshold);
  if (s0.rho < s0.m || s0.has_null_row())
    return fail(Inertia::rank_deficient, 0, "the rows left on the initial state are dependent");
  if (!s0.reduce(opt_.pivot_tol, w.sc))
    return fail(Inertia::not_positive_definite, 0,
                "the cost-to-go is not positive definite on the initial state's free part");
  s0.gains(w.sc);
  return {};
}

void RiccatiSolver::solve(const StageQp& qp, QpSolution& out) {
  detail::check_shape("RiccatiSolver::solve", qp, dims_, np_);
  detail::check_solution("RiccatiSolver::solve", qp, out);
  if (!factored_)
    throw std::logic_error("RiccatiSolver::solve: the last factor() was not `correct`");
  sweep(qp, false, out, border_ > 0);
  if (border_ == 0) return;
  // The border: with w(nu) = w + (dw/dnu) nu every border row c_l' w(nu) + g_l must be 0, so
  // -S nu = C' w + g; then one more sweep with h + C nu. (Adding nu_l times the homogeneous
  // solutions instead saves that sweep but cancels: its error scales with |nu| times their size,
  // not with the solution's; docs/stageqp.md.)
  Work& w = *w_;
  const int np = np_;
  auto nu = w.nuK.head(border_);
  for (int l = 0; l < border_; ++l) {
    const auto [k, i] = lane_[static_cast<std::size_t>(l)];
    const QpStage& q = qp[k];
    const int nx = dims_[static_cast<std::size_t>(k)].nx;
    nu(l) =
        row_on_xt(w.lane_rows.row(l), nx, np, out.x[static_cast<std::size_t>(k)], out.p, q.g(i));
  }
  const auto L = w.schur.C.topLeftCorner(border_, border_).triangularView<Lower>();
  L.solveInPlace(nu);
  L.transpose().solveInPlace(nu);
  for (int k = 0; k < static_cast<int>(dims_.size()); ++k)
    if (nb_[static_cast<std::size_t>(k)] > 0) st_[static_cast<std::size_t>(k)].hb.setZero();
  for (int l = 0; l < border_; ++l) {
    const int k = lane_[static_cast<std::size_t>(l)][0];
    add_row_xt(w.lane_rows.row(l), dims_[static_cast<std::size_t>(k)].nx, np, nu(l),
               st_[static_cast<std::size_t>(k)].hb);
  }
  sweep(qp, true, out);
  for (int l = 0; l < border_; ++l) {
    const auto [k, i] = lane_[static_cast<std::size_t>(l)];
    out.nu[static_cast<std::size_t>(k)](i) = nu(l);
  }
}

// dw/dnu lane by lane: for border row l (stage j, row i) the solution with h_j's x~ part =
// c_l (the row's state and parameter part) and no other right-hand side; of it only S = C' dw/dnu
// is kept. Each lane is computed with exactly the operations of a homogeneous sweep() with that h,
// so the bits are the same; but the stages are the outer loop and the lanes the inner one, so
// that a stage's matrices are read from memory once for all of them rather than once per lane
// (the sweeps are memory-bound). Above its own stage a lane is zero.
void RiccatiSolver::border_sweeps() {
  Work& w = *w_;
  const int np = np_;
  const int K = static_cast<int>(dims_.size()) - 1;
  const int lanes = static_cast<int>(lane_.size());
  for (int k = K; k >= 0; --k) {
    Step& s = st_[static_cast<std::size_t>(k)];
    const StageDims& d = dims_[static_cast<std::size_t>(k)];
    const int nx = d.nx, nxt = nx + np;
    const int own = d.ng - nb_[static_cast<std::size_t>(k)];
    const int nx1 = k < K ? dims_[static_cast<std::size_t>(k) + 1].nx : 0, nxt1 = nx1 + np;
    const int ngam = k < K ? st_[static_cast<std::size_t>(k) + 1].pushed() : 0;
    for (int l = 0; l < lanes; ++l) {
      const int j = lane_[static_cast<std::size_t>(l)][0];
      if (k > j) {
        w.pv_c.col(l).head(nxt).setZero();
        w.dt_c.col(l).head(s.pushed()).setZero();
        w.kv[static_cast<std::size_t>(k)].col(l).setZero();
        continue;
      }
      auto qv = w.q.head(nxt);
      s.r.setZero();
      qv.setZero();
      s.d.head(own).setZero();
      if (k == j) add_row_xt(w.lane_rows.row(l), nx, np, 1.0, qv);
      if (k < K) {
        auto v = w.v.head(nxt1);
        v = w.pv_n.col(l).head(nxt1);
        pull_back(s.F, v, nx1, nx, d.nu, np, s.r, qv);
        auto dg = s.d.segment(own, ngam);
        dg = w.dt_n.col(l).head(ngam);
      }
      s.rhs();
      s.value_vector(qv);
      w.pv_c.col(l).head(nxt) = s.pv;
      w.dt_c.col(l).head(s.pushed()) = s.gamma_rhs();
      w.kv[static_cast<std::size_t>(k)].col(l) = s.kv;
    }
    std::swap(w.pv_n, w.pv_c);
    std::swap(w.dt_n, w.dt_c);
  }
  // Stage 0's x~_0, then forward: the states, and S's rows at each border row's stage.
  Step& s0 = st_.back();
  Step& first = st_[0];
  for (int l = 0; l < lanes; ++l) {
    s0.r = w.pv_n.col(l).head(first.nx);
    s0.d.head(s0.m) = w.dt_n.col(l).head(s0.m);
    s0.rhs();
    w.xt.col(l).head(first.nx) = s0.kv;
  }
  auto S_rows = [&](int k) {
    if (nb_[static_cast<std::size_t>(k)] == 0) return;
    const int nx = dims_[static_cast<std::size_t>(k)].nx;
    for (int a = 0; a < lanes; ++a) {
      if (lane_[static_cast<std::size_t>(a)][0] != k) continue;
      for (int l = 0; l < lanes; ++l)
        w.SK(a, l) = row_on_xt(w.lane_rows.row(a), nx, np, w.xt.col(l).head(nx),
                               w.xt.col(l).segment(nx, np));
    }
  };
  for (int k = 0; k < K; ++k) {
    Step& s = st_[static_cast<std::size_t>(k)];
    Step& n = st_[static_cast<std::size_t>(k) + 1];
    const int nx = dims_[static_cast<std::size_t>(k)].nx,
              nu = dims_[static_cast<std::size_t>(k)].nu;
    const int nx1 = dims_[static_cast<std::size_t>(k) + 1].nx;
    S_rows(k);
    for (int l = 0; l < lanes; ++l) {
      s.xt = w.xt.col(l).head(s.nx);
      s.u = w.kv[static_cast<std::size_t>(k)].col(l);
      s.u.noalias() += s.K * s.xt;
      auto x1 = n.xt.head(nx1);
      x1.setZero();
      push_forward(s.F, s.xt, s.u, nx, nu, np, x1, n.xt);
      w.xt.col(l).head(n.nx) = n.xt;
    }
  }
  S_rows(K);
}

void RiccatiSolver::sweep(const StageQp& qp, bool push, QpSolution& out, bool states_only) {
  Work& w = *w_;
  const int np = np_;
  const int K = static_cast<int>(dims_.size()) - 1;
  // Backward: the right-hand-side parts of the cost-to-go and the feedforward terms.
  for (int k = K; k >= 0; --k) {
    Step& s = st_[static_cast<std::size_t>(k)];
    const StageDims& d = dims_[static_cast<std::size_t>(k)];
    const QpStage& q = qp[k];
    const int nx = d.nx, nu = d.nu, ng = d.ng, nxt = nx + np;
    const int nbk = border_ > 0 ? nb_[static_cast<std::size_t>(k)] : 0;
    const int own = ng - nbk;
    auto qv = w.q.head(nxt);
    s.r = q.h.segment(nx, nu);
    qv.head(nx) = q.h.head(nx);
    qv.tail(np) = q.h.tail(np);
    if (nbk == 0) {
      s.d.head(ng) = q.g;
    } else {
      const std::vector<char>& mask = bmask_[static_cast<std::size_t>(k)];
      for (int r = 0, j = 0; r < ng; ++r)
        if (!mask[static_cast<std::size_t>(r)]) s.d(j++) = q.g(r);
    }
    if (push && nbk > 0) qv += s.hb;  // the border rows have no control part
    if (k < K) {
      const Step& n = st_[static_cast<std::size_t>(k) + 1];
      const int nx1 = dims_[static_cast<std::size_t>(k) + 1].nx, nxt1 = nx1 + np;
      auto v = w.v.head(nxt1);  // P_{k+1} b~ + p_{k+1}
      v = n.pv;
      v.noalias() += n.P.leftCols(nx1) * q.b;
      pull_back(s.F, v, nx1, nx, d.nu, np, s.r, qv);
      const int ngam = n.pushed();
      auto dg = s.d.segment(own, ngam);
      dg = n.gamma_rhs();
      dg.noalias() += n.gamma_rows().leftCols(nx1) * q.b;
    }
    s.rhs();
    s.value_vector(qv);
  }
  // Stage 0: x~_0 and the multipliers of the rows left on it.
  Step& s0 = st_.back();
  Step& first = st_[0];
  s0.r = first.pv;
  s0.d.head(s0.m) = first.gamma_rhs();
  s0.rhs();
  first.xt = s0.kv;
  if (!states_only) {
    s0.multipliers(first.xt, s0.y.head(0), s0.y.head(0));
    first.eta.head(s0.m) = s0.mu.head(s0.m);
  }
  // Forward: controls, states, multipliers (with states_only the states alone, by the same
  // operations).
  for (int k = 0; k <= K; ++k) {
    Step& s = st_[static_cast<std::size_t>(k)];
    const StageDims& d = dims_[static_cast<std::size_t>(k)];
    const QpStage& q = qp[k];
    const int nx = d.nx, ng = d.ng;
    const int nbk = border_ > 0 ? nb_[static_cast<std::size_t>(k)] : 0;
    const int own = ng - nbk;
    s.u = s.kv;
    s.u.noalias() += s.K * s.xt;
    const auto i = static_cast<std::size_t>(k);
    out.x[i] = s.xt.head(nx);
    if (!states_only) {
      s.multipliers(s.u, s.xt, s.eta.head(s.pushed()));
      out.u[i] = s.u;
      if (nbk == 0) {
        out.nu[i] = s.mu.head(ng);
      } else {  // the border rows' multipliers are solve()'s
        const std::vector<char>& mask = bmask_[i];
        for (int r = 0, j = 0; r < ng; ++r)
          if (!mask[static_cast<std::size_t>(r)]) out.nu[i](r) = s.mu(j++);
      }
    }
    if (k < K) {
      Step& n = st_[i + 1];
      const int nx1 = dims_[i + 1].nx, nxt1 = nx1 + np;
      const int ngam = n.pushed();
      auto x1 = n.xt.head(nx1);
      x1 = q.b;
      push_forward(s.F, s.xt, s.u, nx, d.nu, np, x1, n.xt);
      if (states_only) continue;
      n.eta.head(ngam) = s.mu.segment(own, ngam);
      auto v = w.v.head(nxt1);  // lambda~_k = P_{k+1} x~_{k+1} + p_{k+1} + Γ_{k+1}' eta_{k+1}
      v = n.pv;
      v.noalias() += n.P * n.xt;
      v.noalias() += n.gamma_rows().transpose() * n.eta.head(ngam);
      out.lambda[i] = v.head(nx1);
    }
  }
  out.p = first.xt.tail(np);
}

}  // namespace belay::stageqp
