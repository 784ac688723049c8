// How the NLP's stages become a stage QP (core/stageqp), and back.
//
// The interior-point method works on global vectors (x, the rows' values and multipliers); a
// Newton system is a stage QP over w_k = [x_k, u_k, p] whose Hessian is the Lagrangian's plus
// what the method condenses into it: a diagonal per variable (bound terms, delta_w) and rank-one
// terms weight_i * J_i' J_i for every row it does not keep as a hard row (inequality rows with
// their slacks; all stage rows when delta_c > 0). Hard rows are the equality stage rows (when
// delta_c = 0) and the fixed variables (x_lb == x_ub, one unit row each). Dynamics rows are always
// the QP's dynamics, unscaled: the row F_k - x_{k+1} with its -I, so that row scaling never
// breaks the explicit form (a scaled equality row gives the same Newton step).
//
// The feasibility restoration phase relaxes the dynamics rows too (Ipopt relaxes every row): the
// `relaxed` shape gives stage k nx_{k+1} more controls r_k, x_{k+1} = A x + B u + r + b, with the
// Hessian weight_i * s_i^2 on r_i, so the relaxed dynamics stay explicit and the QP a stage QP.
#pragma once

#include <span>
#include <vector>

#include <Eigen/Core>

#include "belay/nlp/stage_structure.hpp"
#include "belay/stageqp/stage_qp.hpp"
#include "belay/stageqp/stage_threads.hpp"

namespace belay::riccati::detail {

enum class RowKind { dynamics, equality, inequality };

// Which rows a Newton system keeps hard: equality stage rows and dynamics (hard); dynamics only,
// the equality rows condensed (soft, delta_c > 0); neither, the dynamics relaxed by extra controls
// (relaxed: the restoration phase).
enum class Shape { hard, soft, relaxed };

class StageMap {
 public:
  // row_kind: per NLP row; fixed: per variable (x_lb == x_ub). Throws std::invalid_argument if a
  // dynamics row is not an equality or the structure's dynamics are implicit.
  StageMap(nlp::StageStructure& s, std::vector<RowKind> row_kind, std::vector<bool> fixed);

  int n_stages() const { return static_cast<int>(stages_.size()); }
  stageqp::StageQp make_qp(Shape shape) const;
  // assemble_matrices, assemble_vectors and jacobian_times spread their stages over `threads`
  // (null: serial; the same bits either way). Not owned. Sizes a scratch per thread.
  void set_threads(stageqp::StageThreads* threads);

  // What the method adds to the Lagrangian Hessian and gradient (global, scaled).
  struct Condensed {
    std::span<const double> diag;        // n: added to H's diagonal (p once)
    std::span<const double> row_weight;  // m: weight of a condensed (or relaxed) row, scaled
    std::span<const double> row_scale;   // m: the rows' scaling factors
  };
  // H, A, B, P, G of qp from the stage blocks (their Jacobians and Hessians, unscaled NLP; the
  // Hessian already weighted by the scaled objective factor and unscaled multipliers).
  void assemble_matrices(const std::vector<nlp::StageBlocks>& blocks, const Condensed& c,
                         Shape shape, stageqp::StageQp& qp) const;
  // h, b, g: grad (n, scaled, the linear term), row_shift (m: h += scaled J_i' shift_i for a
  // condensed row), rhs (m, scaled: the hard rows' and dynamics rows' constant terms).
  void assemble_vectors(const std::vector<nlp::StageBlocks>& blocks, std::span<const double> grad,
                        std::span<const double> row_shift, std::span<const double> row_scale,
                        std::span<const double> rhs, Shape shape, stageqp::StageQp& qp) const;
  // The primal step (n) and the QP multipliers as scaled row multipliers (m; rows condensed into
  // H get none here), and the fixed variables' multipliers (n, 0 elsewhere; unscaled-by-rows).
  // A relaxed row's multiplier is that of its dynamics row: r_i = -lambda_i / H_rr.
  void extract(const stageqp::QpSolution& s, std::span<const double> row_scale, Shape shape,
               std::span<double> dx, std::span<double> y, std::span<double> fixed_mult) const;

  // out = J v (m, unscaled rows) and out = J' y (n) from the stage Jacobian blocks.
  void jacobian_times(const std::vector<nlp::StageBlocks>& blocks, std::span<const double> v,
                      std::span<double> out) const;
  void jacobian_transpose_times(const std::vector<nlp::StageBlocks>& blocks,
                                std::span<const double> y, std::span<double> out) const;

 private:
  struct Stage {
    nlp::StageInfo info;
    std::vector<int> wvar;              // w column -> global variable
    std::vector<int> vcol_to_w;         // v_k column -> w column (-1: x_{k+1})
    std::vector<int> eq_pos, ineq_pos;  // positions in info.rows of equality / inequality rows
    std::vector<int> fixed_w;           // w columns of the fixed variables owned by this stage
  };
  nlp::StageStructure& s_;
  std::vector<RowKind> kind_;
  std::vector<bool> fixed_;
  std::vector<Stage> stages_;
  int n_ = 0, m_ = 0, np_ = 0;
  mutable bool checked_hessian_ = false;  // the Hessian's x_{k+1} columns checked once
  // Scratch per thread, sized for the largest stage (products run several times per iteration
  // and must not allocate): condensed rows of one stage; jacobian_times' and its transpose's.
  struct Scratch {
    Eigen::MatrixXd jw;
    Eigen::VectorXd vk, rows, rows2;
  };
  mutable std::vector<Scratch> scratch_;
  stageqp::StageThreads* threads_ = nullptr;
  // Stage k's sizes in a QP of `shape`: its w columns (x, u, p), x and u alone, and the relaxed
  // shape's extra controls.
  struct Layout {
    const Stage& st;
    int nw, nxu, nr;
  };
  Layout layout(std::size_t k, Shape shape) const;
  // One stage's part of assemble_matrices, assemble_vectors and jacobian_times (the loops over
  // the stages may run on several threads; sc is the running thread's scratch).
  void stage_matrices(std::size_t k, const nlp::StageBlocks& b, const Condensed& c, Shape shape,
                      stageqp::QpStage& q, Scratch& sc) const;
  void stage_vectors(std::size_t k, const nlp::StageBlocks& b, std::span<const double> grad,
                     std::span<const double> row_shift, std::span<const double> row_scale,
                     std::span<const double> rhs, Shape shape, stageqp::QpStage& q) const;
  void stage_jacobian_times(std::size_t k, const nlp::StageBlocks& b, std::span<const double> v,
                            std::span<double> out, Scratch& sc) const;
};

}  // namespace belay::riccati::detail
