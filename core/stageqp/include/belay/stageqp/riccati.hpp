// belay::stageqp::RiccatiSolver — the KKT system of a StageQp by a generalized Riccati recursion.
//
// O(K (nx + nu)^3) per factorization instead of the dense O((K (nx + nu))^3), and the same
// answers as DenseKktSolver (same multiplier convention, same FactorInfo). The recursion follows
// Fatrop's (Vanroye et al. 2023): the hard rows of a stage that have rank in u_k fix as many
// controls; the rest (state constraints) are pushed back to stage k-1 through the dynamics, and
// at stage 0 the remaining rows are imposed on x_0 (and p). docs/stageqp.md derives it.
//
// The global parameters p ride along as a constant state, x~_k = [x_k; p], so every stage's
// recursion sees nx_k + np states; p is solved for at stage 0 with x_0.
//
// What factor() reports (it stops at the first failure, going backward from stage K):
//   - `rank_deficient` at stage k: more rows pushed back to stage k than it has states, or (at
//     stage 0) the rows left on x~_0 are dependent. The rows with the dynamics lose rank.
//   - `not_positive_definite` at stage k: the Hessian of the stage's free controls (the reduced
//     Hessian, after the rows fixed some) has a Cholesky pivot j <= pivot_tol * j * its
//     diagonal entry before elimination; at stage 0 the same for the free part of x~_0.
// The KKT matrix has the inertia (n, m, 0) if and only if neither happens (tests/stageqp check
// it against the dense eigenvalues).
//
// The last stage's rows (a fixed or constrained final state) are by default kept out of the
// recursion as a border: pushed back through the dynamics, they would be eliminated over the last
// stages with pivots of order dt, dt^2, ... and the cost-to-go would carry a deadbeat controller's
// gains (multipliers wrong in their 5th digit on B1 at N = 400). Instead the recursion runs
// without them, and their ng_K multipliers solve the ng_K x ng_K Schur complement
// S = -G_K dw_K/dnu, built in factor() from ng_K solves; solve() then costs two sweeps. S is
// positive definite when the rows are independent of the dynamics and the other rows. If the
// recursion without the rows is not positive definite (H may need the rows to be convex) or S is
// singular, factor() falls back to the recursion with the rows pushed back, and its verdict
// stands. docs/stageqp.md, "Accuracy with terminal rows". RiccatiOptions::weak_row_tol extends the
// border to weak state rows inside the horizon (docs/stageqp.md, "Weak state rows as a border").
//
// After expect_wrong_inertia() the next factor() runs the recursion with the rows pushed back
// first, and its verdict `not_positive_definite` is final: it is the inertia of the whole
// matrix, so the border recursion, which would fail as well and then be followed by that one,
// is skipped. Any other outcome goes on as above. The factorizations that succeed are those of
// the usual order; only the order of the failing ones' work changes (docs/stageqp.md).
//
// All memory is sized in the constructor: factor() and solve() do not allocate (tested), also
// when factor() fails.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "belay/stageqp/stage_qp.hpp"

namespace belay::stageqp {

struct RiccatiOptions {
  // A stage row has no rank in u (and is pushed back) when its remaining control part is at most
  // rank_tol times its own largest entry; a pivot below 1e-14 times the largest entry of the
  // stack is round-off.
  double rank_tol = 1e-8;
  // The j-th Cholesky pivot (j = 1, 2, ...) is not positive if it is <= pivot_tol * j times its
  // own diagonal entry before elimination: its round-off is about j eps times that entry, and
  // the default, about 2.25 eps, leaves a margin above it (1.35e-14 at the 27th pivot of a
  // rappelling stage, 4e-15 at the 8th of its stage-0 block). A flat threshold, 1e-14 and 1e-12
  // before 2026-12-24, failed positive pivots of short blocks at the end of the climb and the
  // gap, where barrier terms of 1e13 sit on diagonals (docs/riccati.md, "pivot_tol").
  double pivot_tol = 5e-16;
  // The row elimination's pivots: among the entries of at least lu_pivot_threshold times the
  // largest magnitude left, the one whose column has the least curvature (the largest
  // |entry| / sqrt(R_jj)). A control pressed against its bound (R_jj = its barrier term, up to
  // 1e15 at the end of a solve) then stays a free coordinate of the reduced Hessian instead of
  // being eliminated into the others, where its term would swamp their curvature in round-off
  // (the inertia test would then see a pivot of 1e-15 of its diagonal). 1: the largest entry
  // (complete pivoting by magnitude).
  double lu_pivot_threshold = 0.1;
  // The last stage's rows as a border (above); false pushes them back like any state rows.
  bool border_last_rows = true;
  // Weak state rows as a border too (0: none). A row of stage k >= 1 without a control part
  // whose state part the controls of stage k-1 reach only weakly (their part at most
  // weak_row_tol times the row's state part after the dynamics) is eliminated, pushed back,
  // through pivots of order dt^2 (a foot put on the wall at touch-down): such rows get their
  // multipliers from the Schur complement instead, like the last stage's. Rows that the state
  // rows of stage k-1 span (a holonomic constraint at every node, a fixed initial state) are not
  // "new" and stay in the recursion. At most max_weak_rows of them (docs/stageqp.md). Their
  // buffers are sized in the constructor: with weak_row_tol 0 there, set_options() cannot turn
  // them on later (no weak rows are then selected).
  double weak_row_tol = 0;
  int max_weak_rows = 32;
};

class RiccatiSolver final : public KktSolver {
 public:
  explicit RiccatiSolver(const StageQp& shape, RiccatiOptions options = {});

  // The tolerances for the next factor() (e.g. a smaller rank_tol when a solve's residual shows
  // that rows were pushed back whose control part mattered).
  void set_options(const RiccatiOptions& options) { opt_ = options; }
  const RiccatiOptions& options() const { return opt_; }
  RiccatiSolver(std::vector<StageDims> dims, int np, RiccatiOptions options = {});
  ~RiccatiSolver() override;
  RiccatiSolver(RiccatiSolver&&) noexcept;
  RiccatiSolver& operator=(RiccatiSolver&&) noexcept;

  FactorInfo factor(const StageQp& qp) override;
  void expect_wrong_inertia() override { expect_wrong_ = true; }
  void solve(const StageQp& qp, QpSolution& out) override;

  // Diagnostics of the last factor(), for logs and tests.
  int control_rank(int k) const;  // controls of stage k fixed by its rows (rho_k)
  int pushed_rows(int k) const;   // rows stage k pushes back to stage k-1 (k = 0: onto x~_0)
  int bordered_rows() const { return border_terminal_; }  // the last stage's rows kept as a border
  int weak_border_rows() const { return border_ - border_terminal_; }  // weak rows bordered

 private:
  struct Step;
  struct Work;
  FactorInfo fail(Inertia what, int k, const char* why);
  // The backward factorization; with `border` the last stage's rows are left out.
  FactorInfo recursion(const StageQp& qp, bool border);
  // One backward and forward pass with the last factorization; with `push`, each border stage's
  // hb (the border rows' C nu) is added to its gradient. With `states_only` the forward pass
  // computes the states alone and writes only out.x and out.p (the border needs them from a
  // first sweep).
  void sweep(const StageQp& qp, bool push, QpSolution& out, bool states_only = false);
  // The border's homogeneous solutions, all lanes in one pass, and S (into the work's SK), from
  // the factorization's copies of the dynamics and of the border rows.
  void border_sweeps();
  // Which rows are a border for this factorization (lane_, bmask_, nb_); returns their number.
  int select_border(const StageQp& qp);

  RiccatiOptions opt_;
  std::vector<StageDims> dims_;
  int np_ = 0;
  std::vector<Step> st_;     // one per stage, then the stage-0 problem on x~_0
  std::unique_ptr<Work> w_;  // temporaries shared by the stages
  bool factored_ = false;
  bool expect_wrong_ = false;  // expect_wrong_inertia() was called for the next factor()
  int border_ = 0;           // border rows (lanes) of the last factor(), the last stage's included
  int border_terminal_ = 0;  // of them, the last stage's rows
  // The border's lanes: (stage, row of its G); per stage which rows are border rows and how many.
  std::vector<std::array<int, 2>> lane_;
  std::vector<std::vector<char>> bmask_;
  std::vector<int> nb_;
  int max_lanes_ = 0;
  std::array<char, 160> notes_{};  // the last failure's FactorInfo::notes
};

}  // namespace belay::stageqp
