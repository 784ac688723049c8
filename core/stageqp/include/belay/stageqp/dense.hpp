// belay::stageqp::DenseKktSolver — the whole KKT matrix, assembled and factored densely.
//
// The reference the Riccati solver is tested against, and a fallback for tiny problems: it costs
// O((n + m)^3) per factorization. Variables are ordered x_0, u_0, x_1, u_1, ..., x_K, p; rows are,
// stage by stage, the hard rows G_k and then the dynamics rows of stage k. The matrix
//
//   [ H  J' ]      H: the stages' Hessians (p blocks summed), J: the rows' Jacobian
//   [ J  0  ]
//
// is equilibrated (J's rows by their largest entry, then Ruiz: D K D with each row's largest entry
// about 1; a congruence keeps the inertia) and diagonalized (a symmetric eigendecomposition),
// which gives both its inertia and the solve. factor() first
// computes the rank of the equilibrated J (a column-pivoted QR of J'): rank below m is
// `rank_deficient`; otherwise any inertia other than (n, m, 0) is `not_positive_definite`.
// Eigenvalues within `zero_tol` times the largest magnitude count as zero.
#pragma once

#include <optional>
#include <string>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include "belay/stageqp/stage_qp.hpp"

namespace belay::stageqp {

struct DenseOptions {
  double zero_tol = 1e-10;  // relative: |eigenvalue| <= zero_tol * max |eigenvalue| is zero
  double rank_tol = 1e-10;  // relative threshold of J's rank (QR pivots against the largest)
};

// The inertia of a symmetric matrix: counts of positive, negative and zero eigenvalues.
struct InertiaCount {
  int positive = 0, negative = 0, zero = 0;
};

class DenseKktSolver final : public KktSolver {
 public:
  explicit DenseKktSolver(const StageQp& shape, DenseOptions options = {});

  FactorInfo factor(const StageQp& qp) override;
  void solve(const StageQp& qp, QpSolution& out) override;

  // The inertia found by the last factor().
  const InertiaCount& inertia() const { return inertia_; }
  // The rank of J found by the last factor().
  int row_rank() const { return row_rank_; }
  // The assembled KKT matrix of the last factor() (for tests and debugging).
  const Eigen::MatrixXd& matrix() const { return kkt_; }

 private:
  DenseOptions opt_;
  std::vector<StageDims> dims_;
  int np_ = 0, n_ = 0, m_ = 0;
  std::vector<int> x_off_, u_off_, g_off_, dyn_off_;  // offsets of blocks in the KKT ordering
  Eigen::MatrixXd kkt_, scaled_, jt_;
  Eigen::VectorXd scale_;  // the equilibration D
  Eigen::VectorXd rhs_, sol_;
  // Made in place (emplace(N) sizes its buffers): Eigen's sized constructor leaves its status
  // unset, which a move-assignment would read.
  std::optional<Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>> eig_;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr_;
  InertiaCount inertia_;
  int row_rank_ = 0;
  bool factored_ = false;
  std::string notes_;  // the last failure's FactorInfo::notes
};

}  // namespace belay::stageqp
