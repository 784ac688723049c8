// The interior-point method's state and steps, shared by the main loop (interior_point.cpp) and
// the feasibility restoration phase (restoration.cpp).
#pragma once

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "belay/nlp/timed_problem.hpp"
#include "belay/riccati/solver.hpp"
#include "belay/stageqp/gmres.hpp"
#include "belay/stageqp/stage_qp.hpp"
#include "belay/stageqp/stage_threads.hpp"
#include "settings.hpp"
#include "stage_map.hpp"

namespace belay::riccati::detail {

using Eigen::VectorXd;
inline constexpr double inf = std::numeric_limits<double>::infinity();
inline constexpr double eps = std::numeric_limits<double>::epsilon();

inline std::size_t z(int i) {
  return static_cast<std::size_t>(i);
}
inline std::span<const double> cs(const VectorXd& v) {
  return {v.data(), static_cast<std::size_t>(v.size())};
}
inline std::span<double> ms(VectorXd& v) {
  return {v.data(), static_cast<std::size_t>(v.size())};
}

// lhs <= rhs up to round-off relative to `base` (Ipopt's Compare_le).
inline bool compare_le(double lhs, double rhs, double base) {
  return lhs - rhs <= 10.0 * eps * std::abs(base);
}

// One solve.
class Method {
 public:
  Method(const Settings& st, nlp::TimedProblem& p, nlp::StageStructure& s, const LogSink& log,
         const nlp::IterationCallback& cb)
      : o_(st),
        p_(p),
        s_(s),
        log_(log),
        cb_(cb),
        n_(p.n_var()),
        m_(p.n_con()),
        border_rows_(st.terminal_rows != Settings::Terminal::push),
        terminal_decided_(st.terminal_rows != Settings::Terminal::automatic) {}

  nlp::Result run(const nlp::Point* warm);

 private:
  // ---- setup ----
  std::unique_ptr<stageqp::KktSolver> make_kkt(const stageqp::StageQp& shape) const;
  void classify();
  void size_buffers();
  // x_ from the guess (or warm start), pushed into its bounds; the point before the push goes to
  // start_ (Ipopt's scaling is computed there).
  void init_point(const nlp::Point* warm, VectorXd& start);
  void compute_scaling(const VectorXd& start);
  void init_slacks_and_multipliers(const nlp::Point* warm);
  void least_squares_multipliers(double max_norm);
  // ---- evaluations ----
  bool eval_values(const VectorXd& x, double& f, VectorXd& g);
  bool eval_derivatives();
  void residual(const VectorXd& g, const VectorXd& s, VectorXd& c) const;
  double theta(const VectorXd& c) const { return c.lpNorm<1>(); }
  // start - mu * (the log barrier of x's and the slacks' bounds); barrier() starts from df f.
  double bound_barrier(double start, const VectorXd& x, const VectorXd& s, double mu) const;
  double barrier(double f, const VectorXd& x, const VectorXd& s) const;
  // ---- optimality ----
  struct Errors {
    double dual = 0, primal = 0, compl_mu = 0, compl0 = 0, sd = 1, sc = 1;
    double dual_u = 0, viol_u = 0, compl_u = 0;
    double e(double mu_compl) const { return std::max({dual / sd, primal, mu_compl / sc}); }
  };
  Errors errors(double mu);
  // The bound pairs of x and s at barrier parameter m: the largest |gap mult - m| and
  // |gap mult|; their multipliers added to sum_z and counted in n_z (for error_scales).
  void bound_complementarity(double m, double& c_mu, double& c_0, double& sum_z, int& n_z) const;
  // Ipopt's s_d and s_c (eq. 5) from the multipliers' sums and counts.
  static void error_scales(double sum_y, double sum_z, int n_y, int n_z, double& sd, double& sc);
  double violation() const;  // of the original rows and bounds, unscaled (the log's inf_pr)
  // ---- step ----
  bool direction();
  bool factor_with_correction();
  bool factor_inertia_corrected();
  // terminal_rows: auto, at the first hard system factored with the right inertia: the same
  // system with the last stage's rows pushed back; kept (and used from then on) if stage K-1
  // then pushes no more rows to K-2 than with the border, i.e. it eliminates them all.
  void decide_terminal_rows();
  bool factor_augmented();  // the penalized system, if positive definite (then selected)
  void use_hard_rows();
  void build_condensed(bool with_hessian_terms);
  void solve_direction(const VectorXd& rhs_c, VectorXd& dx, VectorXd& ds, VectorXd& yplus);
  void dual_steps(const VectorXd& dx, const VectorXd& ds, VectorXd& dzl, VectorXd& dzu,
                  VectorXd& dvl, VectorXd& dvu) const;
  // The same from the point (x, s) at barrier mu, with the current bound multipliers.
  void dual_steps_at(const VectorXd& x, const VectorXd& s, double mu, const VectorXd& dx,
                     const VectorXd& ds, VectorXd& dzl, VectorXd& dzu, VectorXd& dvl,
                     VectorXd& dvu) const;
  double fraction_to_boundary(const VectorXd& dx, const VectorXd& ds, double tau) const;
  double dual_fraction_to_boundary(const VectorXd& dzl, const VectorXd& dzu, const VectorXd& dvl,
                                   const VectorXd& dvu, double tau) const;
  // ---- line search ----
  enum class Accept { no, f_type, h_type };
  // Also Ipopt's filter reset heuristic, so not const: every trial check counts.
  Accept acceptable(double theta_t, double phi_t, double alpha);
  // Ipopt's sufficient decrease of theta or phi against a reference point (theta, phi).
  bool sufficient_decrease(double theta_t, double phi_t, double theta, double phi) const;
  void reset_filter();  // empty, and the heuristic's count with it (Ipopt's acceptor Reset)
  bool line_search();
  // Ipopt's soft restoration phase (BacktrackingLineSearch::TrySoftRestoStep).
  bool soft_restoration_step(bool& original);
  double primal_dual_error(double mu) const;
  struct SavedPoint;
  void save_point(SavedPoint& into) const;  // the current iterate, into into's buffers
  void restore_point(const SavedPoint& p);
  nlp::Result finish_at_acceptable_point(const std::string& why);
  bool backtrack(double alpha_max, double alpha_du, bool skip_first);
  // ---- feasibility restoration (restoration.cpp) ----
  enum class Resto { done, infeasible, failed, stopped, max_iter };
  Resto restoration();
  void bound_multipliers_after(const VectorXd& x0, const VectorXd& s0, const VectorXd& zl0,
                               const VectorXd& zu0, const VectorXd& vl0, const VectorXd& vu0,
                               double mu0);
  void select_qp(Shape shape);
  stageqp::FactorInfo factor_system();  // factors the selected system (every factorization)
  void assemble_vectors(const VectorXd& rhs_c);  // the Newton system's h, b, g
  double raised_delta_w(double d) const;         // Ipopt's increase for a wrong inertia
  double solve_refined();                        // the relative KKT residual left
  double solve_refined_logged();  // the same, the residual in the log at print_level 9
  double augmented_multipliers(const VectorXd& rhs_c);  // equality_rows: augmented
  void accept_step(double alpha_pr, double alpha_du, const VectorXd& dx, const VectorXd& ds,
                   const VectorXd& yplus, const VectorXd& dzl, const VectorXd& dzu,
                   const VectorXd& dvl, const VectorXd& dvu);
  void add_to_filter(double theta, double phi);
  void take_trial(const VectorXd& xt, const VectorXd& st, double ft, const VectorXd& gt,
                  const VectorXd& ct, double a_pr, double a_du, const VectorXd& dx,
                  const VectorXd& ds, const VectorXd& yp, const VectorXd& dzl, const VectorXd& dzu,
                  const VectorXd& dvl, const VectorXd& dvu);
  // ---- output ----
  void print_header();
  void print_iteration(char mode);
  void print_step_limit(double alpha_max) const;
  // f(fraction, is_slack, index, value, bound, step) for every bound the step (dx, ds) moves
  // towards: a variable's (index j of x) or an inequality slack's (index j of s), with the
  // fraction tau (bound - value) / step of the step that reaches tau of the way there.
  template <class F>
  void for_each_bound_ahead(const VectorXd& dx, const VectorXd& ds, double tau, F&& f) const {
    for (int j = 0; j < n_; ++j) {
      if (has_l_[z(j)] && dx[j] < 0)
        f(tau * (xl_[j] - x_[j]) / dx[j], false, j, x_[j], xl_[j], dx[j]);
      if (has_u_[z(j)] && dx[j] > 0)
        f(tau * (xu_[j] - x_[j]) / dx[j], false, j, x_[j], xu_[j], dx[j]);
    }
    for (int j = 0; j < ms_; ++j) {
      if (has_sl_[z(j)] && ds[j] < 0)
        f(tau * (sl_[j] - s_slk_[j]) / ds[j], true, j, s_slk_[j], sl_[j], ds[j]);
      if (has_su_[z(j)] && ds[j] > 0)
        f(tau * (su_[j] - s_slk_[j]) / ds[j], true, j, s_slk_[j], su_[j], ds[j]);
    }
  }
  void say(const std::string& text) const;
  double current_rank_tol() const;
  nlp::Result finish(const std::string& status, bool success, bool acceptable);
  bool time_up() const;

  const Settings& o_;
  nlp::TimedProblem& p_;
  nlp::StageStructure& s_;
  const LogSink& log_;
  const nlp::IterationCallback& cb_;
  const int n_, m_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double stage_eval_time_ = 0;
  // The KKT solve's share (the summary): factor_system() and solve_refined() calls and time.
  double kkt_factor_time_ = 0, kkt_solve_time_ = 0;
  int n_factorizations_ = 0, n_refined_solves_ = 0;
  int n_stage_jac_ = 0, n_stage_hess_ = 0;

  // Problem data (bounds relaxed; slack bounds scaled).
  std::vector<double> x_lb_, x_ub_, g_lb_, g_ub_;  // original
  VectorXd xl_, xu_;
  std::vector<bool> has_l_, has_u_, fixed_;
  std::vector<RowKind> kind_;
  std::vector<int> slack_;  // row -> slack index, -1 for equality rows
  std::vector<int> slack_row_;
  int ms_ = 0;
  VectorXd sl_, su_;
  std::vector<bool> has_sl_, has_su_;
  double df_ = 1;
  VectorXd dg_;
  std::unique_ptr<stageqp::StageThreads> threads_;  // threads > 1 (before map_: it uses them)
  std::unique_ptr<detail::StageMap> map_;
  std::vector<nlp::StageBlocks> blocks_;

  // One Newton system per Shape (hard rows; rows regularized by delta_c; the restoration phase's
  // relaxed rows), each with its KKT solver and iterative refinement's buffers, made on first use.
  struct System {
    stageqp::StageQp qp;
    std::unique_ptr<stageqp::KktSolver> kkt;
    stageqp::QpSolution sol;
    stageqp::StageQp rq;  // residuals for iterative refinement
    stageqp::QpSolution corr;
    stageqp::QpSolution trial;    // a refinement step's candidate (this shape's sizes)
    stageqp::QpSolution saved;    // a solve's solution while a finer rank_tol is tried
    stageqp::GmresRefiner gmres;  // refinement_method: gmres
    // A refinement step of a solve with this factorization was rejected (it did not lower the
    // residual): the other solves with it skip theirs (solve_refined). Reset by factor_system().
    bool refinement_futile = false;
    // The refinement's backward-error test has seen this factorization's matrix (|K| kept in
    // the refiner). Reset by factor_system().
    bool backward_seen = false;
  };
  System sys_[3];
  System& sys(Shape s) { return sys_[static_cast<int>(s)]; }

  // Iterate.
  VectorXd x_, s_slk_, y_, zl_, zu_, vl_, vu_;
  double f_ = 0;
  VectorXd g_, c_, grad_;
  double mu_ = 0.1, tau_ = 0.99;
  // Condensed terms of the current Newton system.
  VectorXd diag_, row_weight_, qp_grad_, row_shift_, sigma_s_;
  VectorXd ybar_;  // the condensed equality rows' multiplier estimate (soft shapes)
  double delta_w_ = 0, delta_c_ = 0, delta_w_last_ = 0;
  bool needed_delta_w_ = false;  // the last inertia correction ended with delta_w > 0
  // The last stage's rows as a border (terminal_rows; auto: until decide_terminal_rows()).
  bool border_rows_;
  bool terminal_decided_;
  Shape shape_ = Shape::hard;
  bool soft_ = false;       // shape_ != hard: the equality rows are condensed
  bool augmented_ = false;  // soft_ for equality_rows: augmented (solved to the hard rows)
  stageqp::StageQp* qp_ = nullptr;
  stageqp::KktSolver* kkt_ = nullptr;
  stageqp::QpSolution* sol_ = nullptr;
  // Direction.
  VectorXd dx_, ds_, yplus_, dzl_, dzu_, dvl_, dvu_;
  // Buffers that an iteration reuses instead of allocating (sized by size_buffers()): the line
  // search's trial point, a second-order correction's right-hand side and step, and scratch.
  VectorXd trial_x_, trial_s_, trial_g_, trial_c_;
  struct {
    VectorXd c, dx, ds, yplus, dzl, dzu, dvl, dvu;
  } soc_;
  VectorXd lam_, jty_, gphis_, jdx_;
  // Line search state. The filter's entries, and Ipopt's filter reset heuristic's state:
  // whether the last rejected trial was rejected by the filter (after passing the
  // sufficient-decrease test), and the iterations in a row whose accepted trial followed such a
  // rejection. One struct, so that the restoration phase sets all of it aside at once.
  struct Filter {
    std::vector<std::pair<double, double>> entries;
    bool last_reject = false;
    int rejections = 0;
    // (theta, phi) is not dominated by an entry.
    bool accepts(double theta, double phi) const {
      for (const auto& [tf, pf] : entries)
        if (theta >= tf && phi >= pf) return false;
      return true;
    }
  };
  Filter filter_;
  double theta_max_ = inf, theta_min_ = 0;
  double alpha_pr_ = 0, alpha_du_ = 0;
  double theta_cur_ = 0, phi_cur_ = 0, gd_ = 0;  // at the current iterate, for the line search
  int ls_trials_ = 0;
  char alpha_char_ = ' ';
  bool tiny_step_ = false;
  int iter_ = 0;
  struct SavedPoint {  // an iterate, without its derivatives
    VectorXd x, s, y, zl, zu, vl, vu, g, c;
    double f = 0;
    int iter = -1;  // -1: none yet
  };
  // Watchdog (Ipopt's): shortened steps in a row, and the point where it started with its
  // direction and line-search state.
  struct Snapshot {
    SavedPoint point;
    VectorXd dx, ds, yplus, dzl, dzu, dvl, dvu;
    double mu = 0, tau = 0, theta = 0, phi = 0, gd = 0, alpha_max = 0, alpha_du = 0;
    std::vector<std::pair<double, double>> filter;
  };
  int shortened_ = 0, watchdog_trials_ = 0;
  bool in_watchdog_ = false;
  Snapshot wd_;
  int acceptable_count_ = 0;
  bool current_acceptable_ = false;   // the iterate passed the acceptable tests this iteration
  SavedPoint acceptable_point_;       // the last acceptable iterate
  SavedPoint soft_keep_;              // the iterate a soft restoration step may return to
  bool in_soft_resto_ = false;        // in Ipopt's soft restoration phase
  bool derivatives_current_ = false;  // eval_derivatives() already ran at this iterate
  int soft_resto_count_ = 0;
  std::vector<double> fixed_mult_;
  std::string regularization_notes_;
  int n_delta_c_ = 0;
  double last_residual_ = 0;    // of the last solve_direction
  int n_augmented_ = 0;         // Newton systems solved with the rows as a penalty
  int n_rank_refinements_ = 0;  // rank_tol lowered after a residual
  int n_refine_skipped_ = 0;    // solves not refined for that (the summary)
  int n_gmres_solves_ = 0;      // refinement_method gmres: its preconditioner solves (summary)
  int rank_futile_ = 0;         // finer rank_tol trials in a row that did not help
  int n_solves_ = 0, n_inaccurate_solves_ = 0;  // Newton solves; those left above 1e-8
  double worst_residual_ = 0;                   // their largest relative residual
  int n_emergency_ = 0;            // directions that could not be computed (restoration instead)
  int max_weak_rows_ = 0;          // weak_row_tol: the most weak rows bordered in one factorization
  std::string resto_failure_;      // why the last failed restoration phase failed (the summary)
  int n_filter_resets_ = 0;        // Ipopt's filter reset heuristic's resets (the summary)
  int n_resto_resets_ = 0;         // second-level restorations: p and n reset (the summary)
  bool resto_reset_last_ = false;  // the phase's last iteration was such a reset
};

}  // namespace belay::riccati::detail
