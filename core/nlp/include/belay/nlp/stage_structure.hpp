// belay::nlp::StageStructure — an NLP seen as a chain of stages, for solvers that exploit it.
//
// An optimal-control NLP is a chain of K stages. Stage k owns its states x_k and its controls
// u_k (for a transcription: the model's controls, dt_k and the interval's collocation points),
// and the only rows that couple two stages are the dynamics from stage k to k+1. Global
// parameters p (a free horizon T) may enter every stage. Fatrop's and acados' solvers factor the
// KKT system of such a problem stage by stage in O(K) with small dense blocks; this interface
// gives them what they read, straight from the NLP's compiled stage functions, without the
// global sparse triplets.
//
// Every variable belongs to exactly one stage's x or u, or to the parameters; every row belongs
// to exactly one stage, as a dynamics row of stage k (it reads x_{k+1}, and nothing else of
// stage k+1) or a stage row (it reads only x_k, u_k and p). A cost instance belongs to a stage the
// same way. A problem whose rows do not fit (a row coupling u_k and u_{k+1}, or stages k and
// k+2) has no stage structure: Problem::stage_structure() returns null and says why.
//
// Blocks are dense, over the stage's local vector
//
//     v_k = [x_k, u_k, x_{k+1}, p]        (the last stage: [x_N, p], no u and no next state)
//
// so that [A_k B_k] = the dynamics Jacobian's columns of x_k and u_k, and so on (see the column
// offsets in StageInfo). The stage's Lagrangian Hessian block is the part of
// sigma grad^2 f + sum_i lambda_i grad^2 g_i that the stage's own cost instances and rows
// contribute, over v_k, full and symmetric; the flat Hessian of the NLP is the sum over stages of
// these blocks scattered to the global indices (entries of x_{k+1} or p that several stages touch
// add up). The same holds for the cost and its gradient. nlp::compare_stage_structure() checks it.
//
// Dynamics rows come in two forms. Explicit (multiple shooting): the stage's dynamics rows are
// F_k(x_k, u_k, p) - x_{k+1} = 0, one per entry of x_{k+1} in that order, so the x_{k+1} columns of
// their Jacobian are -I and no Hessian entry involves x_{k+1}. Implicit (collocation): any rows
// e_k(x_k, u_k, x_{k+1}, p) = 0.
//
// Evaluation, like the flat NLP's, returns false when a value is not finite, and does not
// allocate: the blocks are sized once by make_blocks().
#pragma once

#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace belay::nlp {

// A contiguous range of indices.
struct Range {
  int offset = 0;
  int size = 0;
  int end() const { return offset + size; }
  bool contains(int i) const { return i >= offset && i < end(); }
};

// The dimensions and rows of one stage.
struct StageInfo {
  Range x;                         // x_k in the decision vector
  Range u;                         // u_k (empty at the last stage)
  int nx_next = 0;                 // entries of x_{k+1} in v_k (0 at the last stage)
  int np = 0;                      // entries of p in v_k (the problem's parameters)
  std::vector<int> dynamics_rows;  // global rows coupling stage k to k+1, increasing
  std::vector<int> rows;           // global stage-local rows, increasing

  // Column offsets in v_k = [x_k, u_k, x_{k+1}, p] and its size.
  int col_x() const { return 0; }
  int col_u() const { return x.size; }
  int col_next() const { return x.size + u.size; }
  int col_p() const { return x.size + u.size + nx_next; }
  int nv() const { return x.size + u.size + nx_next + np; }
};

// Values and derivatives of one stage, dense over v_k (see above). Sized by make_blocks().
struct StageBlocks {
  Eigen::VectorXd dynamics;  // the dynamics rows' values, in StageInfo::dynamics_rows order
  Eigen::MatrixXd dynamics_jacobian;  // dynamics_rows x nv
  Eigen::VectorXd g;                  // the stage rows' values, in StageInfo::rows order
  Eigen::MatrixXd g_jacobian;         // rows x nv
  double cost = 0;                    // the stage's share of f
  Eigen::VectorXd gradient;           // its gradient, nv
  Eigen::MatrixXd hessian;            // nv x nv, symmetric, full
};

class StageStructure {
 public:
  virtual ~StageStructure() = default;

  virtual int n_stages() const = 0;
  virtual const StageInfo& stage(int k) const = 0;
  // The global parameters in the decision vector (size 0 if none).
  virtual Range parameters() const = 0;
  // True if every stage's dynamics rows have the explicit form F_k - x_{k+1} (see above).
  virtual bool explicit_dynamics() const = 0;

  // One StageBlocks per stage, sized.
  std::vector<StageBlocks> make_blocks() const;

  // calc: dynamics and stage row values and the stage costs at x.
  virtual bool eval_values(std::span<const double> x, std::vector<StageBlocks>& blocks) = 0;
  // calcDiff: their Jacobians and the cost gradients at x.
  virtual bool eval_jacobians(std::span<const double> x, std::vector<StageBlocks>& blocks) = 0;
  // The Lagrangian Hessian blocks at x for the cost weight sigma and the multipliers lambda of
  // all rows (n_con, in the NLP's row order). Entries that no second derivative of the stage can
  // reach (with explicit dynamics: every entry in x_{k+1}) are left as they are, zero in blocks
  // from make_blocks(); callers that write into the blocks must keep them zero.
  virtual bool eval_hessians(std::span<const double> x, double sigma,
                             std::span<const double> lambda, std::vector<StageBlocks>& blocks) = 0;
};

class Problem;

// How far the stage view of `problem` is from its flat view at one point: the largest absolute
// difference of the cost, the gradient, g, the Jacobian and the Lagrangian Hessian assembled from
// the stage blocks against the flat evaluations, and whether every variable and row belongs to
// exactly one stage (or the parameters). Throws std::invalid_argument if the problem has no
// stage structure.
struct StageStructureCheck {
  double cost = 0, gradient = 0, g = 0, jacobian = 0, hessian = 0;
  bool partition = false;          // variables and rows each owned exactly once
  std::vector<std::string> notes;  // what is wrong with the partition, if anything
  double max_error() const;
};
StageStructureCheck compare_stage_structure(Problem& problem, std::span<const double> x,
                                            double sigma, std::span<const double> lambda);

}  // namespace belay::nlp
