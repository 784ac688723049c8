// The interior-point method's settings: the option table read into plain fields once per solve.
#pragma once

#include <string>

#include "belay/nlp/solver.hpp"

namespace belay::riccati::detail {

struct Settings {
  // Termination (Ipopt's meaning).
  double tol, dual_inf_tol, constr_viol_tol, compl_inf_tol;
  double acceptable_tol, acceptable_dual_inf_tol, acceptable_constr_viol_tol,
      acceptable_compl_inf_tol;
  int acceptable_iter, max_iter;
  double max_cpu_time;
  // Barrier.
  double mu_init, mu_min, mu_max, barrier_tol_factor, mu_linear_decrease_factor,
      mu_superlinear_decrease_power, tau_min;
  // Initialization.
  double bound_push, bound_frac, slack_bound_push, slack_bound_frac, bound_mult_init_val,
      constr_mult_init_max, bound_relax_factor;
  bool warm_start_init_point;
  double warm_start_bound_push, warm_start_mult_bound_push;
  // Scaling.
  bool gradient_scaling;
  double nlp_scaling_max_gradient, nlp_scaling_min_value, obj_scaling_factor;
  // Line search.
  int max_soc;
  double kappa_soc, alpha_red_factor, alpha_min_frac, theta_max_fact, theta_min_fact, eta_phi,
      delta, s_phi, s_theta, gamma_phi, gamma_theta, kappa_sigma;
  int watchdog_shortened_iter_trigger, watchdog_trial_iter_max;
  int max_filter_resets, filter_reset_trigger;
  // Inertia correction.
  double first_hessian_perturbation, min_hessian_perturbation, max_hessian_perturbation,
      perturb_inc_fact_first, perturb_inc_fact, perturb_dec_fact, jacobian_regularization_value,
      jacobian_regularization_exponent;
  // Restoration.
  double required_infeasibility_reduction, resto_penalty_parameter,
      soft_resto_pderror_reduction_factor;
  int max_soft_resto_iters;
  int max_resto_iter;
  bool resto_relax_dynamics, start_with_resto, resto_second_level, resto_proximity_exact;
  double constr_mult_reset_threshold, bound_mult_reset_threshold;
  // Linear algebra and output.
  std::string kkt_solver;
  double rank_tol, weak_row_tol, pivot_tol, lu_pivot_threshold;
  int min_refinement_steps, max_refinement_steps;
  double refinement_tol;
  double refinement_backward_tol;  // 0: not tested
  bool refinement_gmres;
  enum class Terminal { automatic, border, push } terminal_rows;
  enum class Rows { hard, augmented, automatic } equality_rows;
  double augmented_delta;
  int print_level;
  bool print_step_limit;
  int threads;  // the KKT solve's stage loops (stageqp::StageThreads)
};

Settings read_settings(const nlp::OptionMap& options);

}  // namespace belay::riccati::detail
