// belay::stageqp — a stage QP's solve refined by GMRES, the factorization as its preconditioner.
//
// Iterative refinement (s += M^-1 r, M^-1 the factorization's solve) converges only while
// M^-1 is close to the KKT matrix K's inverse, ||I - K M^-1|| < 1. The Riccati recursion's rank
// decisions (a row with little rank in u_k pushed back, a pivot treated as zero) make M^-1 the
// inverse of a nearby matrix that differs from K in a few directions, and near an interior-point
// solution K's condition (1e14 on the rappelling jump) magnifies round-off the same way: there
// refinement stalls after its first step, or makes things worse. GMRES on K c = -r, right-
// preconditioned by M^-1, needs no such bound: K M^-1 = I + E with E of rank q is solved exactly
// in q + 1 steps (Saad, Iterative Methods for Sparse Linear Systems, 2nd ed., §6.5 and §9.3),
// and each step costs what a refinement step costs, one solve with the factorization and one
// product with K, plus orthogonalization against the earlier steps' vectors (O(n) each).
//
// The vectors are the QP's flattened: a residual as (h_k over x_k and u_k, b_k, g_k per stage,
// then the p rows' sum), a solution as (x_k, u_k, lambda_k, nu_k per stage, then p).
#pragma once

#include <Eigen/Core>

#include "belay/stageqp/stage_qp.hpp"

namespace belay::stageqp {

class GmresRefiner {
 public:
  GmresRefiner() = default;
  // Buffers for QPs of `shape`'s dimensions and Krylov spaces of at most `restart` vectors
  // (restart >= 1); nothing is allocated after construction.
  GmresRefiner(const StageQp& shape, int restart);

  struct Outcome {
    double residual = 0;  // kkt_residual's measure of s on return (the largest absolute entry)
    double initial = 0;   // the same before refinement
    int solves = 0;       // solves with the factorization (the preconditioner's applications)
    // The backward error of s (kkt_residual_backward) before and on return; 0 if backward_tol
    // was 0 (not computed).
    double backward = 0, initial_backward = 0;
  };

  // Improves s, a solution of qp computed with kkt's last factorization (of qp's matrix or of a
  // nearby one), until its KKT residual is at most tol, or its componentwise backward error
  // (kkt_residual_backward()) at most backward_tol (> 0; 0: not tested), or max_solves further
  // solves were made (restarting every `restart` of them). s is replaced only by a better
  // iterate, so the result is never worse than s: one with a smaller backward error when
  // backward_tol > 0, with a smaller residual otherwise. kkt's factorization must be `correct`.
  //
  // The backward error is what refinement can lower: once it is at round-off (a few eps), the
  // residual that is left is the round-off of K s itself, and further solves only shuffle it.
  // Its denominators are computed once, for s as given (backward_error_scale), and each
  // refined residual is measured against them. Each restart cycle then aims at the residual's
  // reduction that backward_tol asks for (its 2-norm by backward_tol / the backward error, at
  // least down to tol). `same_matrix`: qp's matrix is that of the last refine() call that
  // tested the backward error (then |K| 1 is not computed again; the second-order corrections'
  // solves share their Newton system's matrix).
  Outcome refine(const StageQp& qp, KktSolver& kkt, QpSolution& s, double tol, int max_solves,
                 double backward_tol = 0, bool same_matrix = false);

  int restart() const { return restart_; }
  // The products with K and the residuals over these threads' stages (null: serial; the same
  // bits either way), their buffers sized on every thread now (reserve_scratch). Not owned; must
  // outlive the refiner's use of them.
  void set_threads(StageThreads* threads);

 private:
  void pack_rhs(const StageQp& from, Eigen::Ref<Eigen::VectorXd> to) const;
  void unpack_rhs(const Eigen::Ref<const Eigen::VectorXd>& from, StageQp& to) const;
  void pack_solution(const QpSolution& from, Eigen::Ref<Eigen::VectorXd> to) const;
  // One restart cycle from s (its residual rhs in work_ already): s += the cycle's correction,
  // at most `budget` solves, until the residual's 2-norm estimate is at most tol or `reduction`
  // times its start; returns the solves made.
  int cycle(const StageQp& qp, KktSolver& kkt, QpSolution& s, double tol, double reduction,
            int budget);

  int restart_ = 0;
  StageThreads* threads_ = nullptr;
  Eigen::Index n_ = 0;
  StageQp work_;               // right-hand sides for the preconditioner and products with K
  BackwardErrorWork scale_;    // the backward error's denominators
  QpSolution z_sol_;           // one preconditioned vector, unflattened
  QpSolution best_;            // the iterate with the smallest residual so far
  Eigen::MatrixXd V_, Z_, H_;  // Arnoldi basis (residual space), preconditioned basis, Hessenberg
  Eigen::VectorXd cs_, sn_, g_, y_, w_;
};

}  // namespace belay::stageqp
