// belay::stageqp — an equality-constrained QP in stage form, and the KKT solvers that factor it.
//
// An interior-point method for an optimal-control NLP solves, at every iteration, a Newton system
// whose matrix is the KKT matrix of a QP with the problem's stage structure. After the IPM has
// condensed its inequality slacks and bound multipliers into the stage Hessians (diagonal and
// rank-m terms), what is left is
//
//   minimize    sum_k  1/2 w_k' H_k w_k + h_k' w_k           w_k = [x_k; u_k; p]
//   subject to  x_{k+1} = A_k x_k + B_k u_k + P_k p + b_k     k = 0 .. K-1   (dynamics)
//               G_k w_k + g_k = 0                              k = 0 .. K     (hard stage rows)
//
// over K+1 stages; stage K has no controls and no dynamics. p (np entries) is one vector shared by
// every stage (a free horizon T): its Hessian and gradient are the sums of the stages' p blocks.
// Fixed variables and the stage's equality rows are hard rows; stage rows may be rank-deficient
// and may have no rank in u_k (a state constraint such as a foot on the wall at touch-down).
//
// Multipliers, with the Lagrangian
//
//   L = sum_k [ 1/2 w_k' H_k w_k + h_k' w_k + nu_k' (G_k w_k + g_k) ]
//       + sum_{k<K} lambda_k' (A_k x_k + B_k u_k + P_k p + b_k - x_{k+1})
//
// so that at the solution
//   H_k w_k + h_k + G_k' nu_k + [A_k B_k P_k]' lambda_k - [I 0 0]' lambda_{k-1} = 0
// (the p entries summed over k). This is nlp::Point's convention for rows written
// F_k(x_k, u_k, p) - x_{k+1} = 0 and G w + g = 0: the QP's multipliers are the NLP's new
// multipliers of the same rows.
//
// The inertia an IPM needs (Wächter & Biegler 2006, §3.1: n positive, m negative, no zero
// eigenvalues) holds if and only if the hard rows together with the dynamics have full row rank
// and H is positive definite on their null space. KktSolver::factor() says which of the two fails:
// `not_positive_definite` (raise delta_w) or `rank_deficient` (regularize the hard rows, delta_c).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

namespace belay::stageqp {

// The sizes of one stage.
struct StageDims {
  int nx = 0;  // states x_k
  int nu = 0;  // controls u_k (0 at the last stage)
  int ng = 0;  // hard stage rows
};

// The data of one stage (n_w = nx + nu + np columns, over [x_k, u_k, p]).
struct QpStage {
  Eigen::MatrixXd H;  // n_w x n_w, symmetric, full
  Eigen::VectorXd h;  // n_w
  Eigen::MatrixXd A;  // nx_{k+1} x nx      (empty at the last stage)
  Eigen::MatrixXd B;  // nx_{k+1} x nu
  Eigen::MatrixXd P;  // nx_{k+1} x np
  Eigen::VectorXd b;  // nx_{k+1}
  Eigen::MatrixXd G;  // ng x n_w
  Eigen::VectorXd g;  // ng
};

// A stage QP: dimensions fixed at construction, data written in place by its user.
class StageQp {
 public:
  StageQp() = default;
  // Sizes every block (zero); dims.size() = K + 1 stages, dims.back().nu must be 0.
  StageQp(std::vector<StageDims> dims, int np);

  int n_stages() const { return static_cast<int>(dims_.size()); }
  const StageDims& dims(int k) const { return dims_[static_cast<std::size_t>(k)]; }
  const std::vector<StageDims>& all_dims() const { return dims_; }
  int np() const { return np_; }
  int n_var() const;  // sum of nx + nu, plus np
  int n_row() const;  // dynamics rows plus hard rows

  QpStage& operator[](int k) { return stages_[static_cast<std::size_t>(k)]; }
  const QpStage& operator[](int k) const { return stages_[static_cast<std::size_t>(k)]; }

 private:
  std::vector<StageDims> dims_;
  int np_ = 0;
  std::vector<QpStage> stages_;
};

// A primal-dual solution of a StageQp (sized by make_solution()).
struct QpSolution {
  std::vector<Eigen::VectorXd> x, u;  // per stage
  Eigen::VectorXd p;
  std::vector<Eigen::VectorXd> lambda;  // dynamics multipliers, nx_{k+1} per stage k < K
  std::vector<Eigen::VectorXd> nu;      // hard-row multipliers, ng per stage
};
QpSolution make_solution(const StageQp& qp);

// What factor() found.
enum class Inertia {
  correct,                // the KKT matrix has the inertia (n, m, 0): solve() may be called
  not_positive_definite,  // H is not positive definite on the null space of the rows
  rank_deficient,         // the hard rows with the dynamics do not have full row rank
};
struct FactorInfo {
  Inertia inertia = Inertia::correct;
  int stage = -1;  // the stage where the test failed, if it failed
  // For logs: what failed where (empty if correct). It points into the solver, valid until its
  // next factor(): an inertia correction factors several times per iteration, and a message
  // built per failure would allocate each time.
  std::string_view notes;
};

// A KKT solver for one shape of StageQp; all its memory is sized at construction.
class KktSolver {
 public:
  virtual ~KktSolver() = default;
  // Factors the KKT matrix of qp (reads H, A, B, P, G; not h, b, g). qp must have the shape the
  // solver was made for.
  virtual FactorInfo factor(const StageQp& qp) = 0;
  // A hint for the next factor() only: the caller expects the inertia to be wrong (an inertia
  // correction's unperturbed trial after an iteration that needed a perturbation). A solver that
  // has several ways to its verdict may then take the one that fails cheapest first. The
  // default ignores it.
  virtual void expect_wrong_inertia() {}
  // Solves for the right-hand side of qp (reads h, b, g) with the last factorization, which must
  // have been `correct`. May be called several times per factorization (second-order corrections).
  virtual void solve(const StageQp& qp, QpSolution& out) = 0;
};

class StageThreads;  // stage_threads.hpp

// The largest absolute KKT residual of `s` for `qp`: stationarity, dynamics and hard rows.
double kkt_residual(const StageQp& qp, const QpSolution& s);
// The same residual as a right-hand side: out's h, b and g (out has qp's shape) are set so that
// solving `out` with qp's factorization gives the correction that iterative refinement adds to s.
// With `threads`, the stages are spread over them (the same bits; stage_threads.hpp), here and in
// kkt_product, backward_error_scale and kkt_residual_backward.
void kkt_residual_rhs(const StageQp& qp, const QpSolution& s, StageQp& out,
                      StageThreads* threads = nullptr);
// K s alone (qp's h, b and g left out), in out's h, b and g laid out as kkt_residual_rhs's.
void kkt_product(const StageQp& qp, const QpSolution& s, StageQp& out,
                 StageThreads* threads = nullptr);
// These products keep a buffer per thread, grown on a thread's first product of a larger shape.
// reserve_scratch() grows it for `shape` on every one of `threads` (or the caller's, if null), so
// that no later product allocates, whichever thread gets which stages (GmresRefiner::set_threads
// calls it).
void reserve_scratch(const StageQp& shape, StageThreads* threads);
// The largest absolute entry of qp's h, b and g (NaN if one is NaN): kkt_residual's measure of a
// residual from kkt_residual_rhs.
double max_abs_rhs(const StageQp& qp);
// The componentwise backward error of a solution s (Oettli and Prager): the smallest w such that
// s solves a system whose every matrix and right-hand-side entry differs from qp's by at most w
// times its own magnitude, max_i |r_i| / (|K| |s| + |rhs|)_i for the residual r = K s + rhs. A
// row whose terms cancel (|K| |s| + |rhs| at most 1000 n eps times its normwise size
// (|K| 1)_i max|s| + |rhs_i|) is measured against that size instead (Arioli, Demmel and Duff,
// SIAM J. Matrix Anal. Appl. 10, 1989): its entries are round-off of nothing. A solve at
// round-off has w of a few eps whatever K's condition and scaling; refinement cannot do better,
// so it can stop there (as LAPACK's dgerfs does).
//
// BackwardErrorWork holds the denominators. backward_error_scale() computes them for s (a pass
// over the matrices, |K| |s|; for a new matrix, not `same_matrix` (that of the last call with
// `work`), |K| 1 from the same pass); backward_error() is the error of a residual laid out as
// kkt_residual_rhs's against them, one pass over the vectors (NaN if the residual is not
// finite). Refinement changes s by far less than s, so a refiner computes the scale once per
// solve and tests each refined residual against it. kkt_residual_backward() is
// kkt_residual_rhs(qp, s, out) (bit for bit), the scale for s and the error of out.
struct BackwardErrorWork {
  BackwardErrorWork() = default;
  explicit BackwardErrorWork(const StageQp& shape);  // buffers for QPs of this shape
  // The denominators, laid out as a residual; |K| 1 (kept for the same matrix); the p rows'
  // |rhs| (summed over the stages).
  StageQp scale, rows;
  Eigen::VectorXd p_rhs;
};
void backward_error_scale(const StageQp& qp, const QpSolution& s, BackwardErrorWork& work,
                          bool same_matrix = false, StageThreads* threads = nullptr);
double backward_error(const StageQp& residual, const BackwardErrorWork& work);
double kkt_residual_backward(const StageQp& qp, const QpSolution& s, StageQp& out,
                             BackwardErrorWork& work, bool same_matrix = false,
                             StageThreads* threads = nullptr);

// Which build of this library the program runs: "portable", "x86-64-v3" (the build that the
// dynamic loader takes from glibc-hwcaps/x86-64-v3/ on a CPU with AVX2 and FMA,
// core/stageqp/CMakeLists.txt) or the -march of a build for one CPU. Its round-off differs from
// the portable build's (FMA), so a solver's log says which one it used.
const char* build_target();

}  // namespace belay::stageqp
