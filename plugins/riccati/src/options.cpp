// The options of the interior-point solver: Ipopt's names and defaults (Ipopt 3.11's option
// reference) where the meaning is the same, and belay's own for the linear algebra.
#include <limits>

#include "belay/nlp/options.hpp"
#include "belay/riccati/solver.hpp"
#include "settings.hpp"

namespace belay::riccati {

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();
using nlp::OptionInfo;
constexpr double int_max = std::numeric_limits<int>::max();
}  // namespace

const nlp::OptionTable& option_table() {
  static const nlp::OptionTable table(
      "riccati",
      {
          // Termination.
          OptionInfo::real("tol", 1e-8, 0, inf, "Desired relative convergence tolerance (scaled)"),
          OptionInfo::real("dual_inf_tol", 1, 0, inf,
                           "Absolute tolerance on the dual infeasibility"),
          OptionInfo::real("constr_viol_tol", 1e-4, 0, inf,
                           "Absolute tolerance on the constraint violation"),
          OptionInfo::real("compl_inf_tol", 1e-4, 0, inf,
                           "Absolute tolerance on the complementarity"),
          OptionInfo::real("acceptable_tol", 1e-6, 0, inf, "'Acceptable' convergence tolerance"),
          OptionInfo::integer("acceptable_iter", 15, 0, int_max,
                              "Consecutive acceptable iterates that end the solve (0: never)"),
          OptionInfo::real("acceptable_dual_inf_tol", 1e10, 0, inf,
                           "'Acceptable' threshold for the dual infeasibility"),
          OptionInfo::real("acceptable_constr_viol_tol", 1e-2, 0, inf,
                           "'Acceptable' threshold for the constraint violation"),
          OptionInfo::real("acceptable_compl_inf_tol", 1e-2, 0, inf,
                           "'Acceptable' threshold for the complementarity"),
          OptionInfo::integer("max_iter", 3000, 0, int_max, "Maximum number of iterations"),
          OptionInfo::real("max_cpu_time", 1e6, 0, inf, "Maximum wall time of the solve [s]"),
          // Barrier parameter.
          OptionInfo::real("mu_init", 0.1, 0, inf, "Initial barrier parameter"),
          OptionInfo::real("mu_min", 1e-11, 0, inf, "Minimum barrier parameter"),
          OptionInfo::real("mu_max", 1e5, 0, inf, "Maximum barrier parameter"),
          OptionInfo::real("barrier_tol_factor", 10, 0, inf,
                           "kappa_epsilon: barrier subproblem tolerance factor"),
          OptionInfo::real("mu_linear_decrease_factor", 0.2, 0, 1, "kappa_mu"),
          OptionInfo::real("mu_superlinear_decrease_power", 1.5, 1, 2, "theta_mu"),
          OptionInfo::real("tau_min", 0.99, 0, 1,
                           "Lower bound on the fraction-to-boundary parameter"),
          // Initialization.
          OptionInfo::real("bound_push", 1e-2, 0, inf,
                           "Initial push of x into its bounds (absolute)"),
          OptionInfo::real("bound_frac", 1e-2, 0, 0.5,
                           "Initial push of x into its bounds (relative)"),
          OptionInfo::real("slack_bound_push", 1e-2, 0, inf, "The same for the slacks (absolute)"),
          OptionInfo::real("slack_bound_frac", 1e-2, 0, 0.5, "The same for the slacks (relative)"),
          OptionInfo::real("bound_mult_init_val", 1, 0, inf, "Initial bound multipliers"),
          OptionInfo::real(
              "constr_mult_init_max", 1e3, 0, inf,
              "Least-squares multipliers larger than this are discarded (0: no estimate)"),
          OptionInfo::real("bound_relax_factor", 1e-8, 0, inf, "Relative relaxation of the bounds"),
          OptionInfo::choice("warm_start_init_point", {"no", "yes"},
                             "yes: start from the warm start's multipliers too"),
          OptionInfo::real("warm_start_bound_push", 1e-3, 0, inf, "bound_push of a warm start"),
          OptionInfo::real("warm_start_mult_bound_push", 1e-3, 0, inf,
                           "Smallest bound multiplier of a warm start"),
          // Scaling.
          OptionInfo::choice("nlp_scaling_method", {"gradient-based", "none"},
                             "Scaling of the objective and the rows from their gradients at x0"),
          OptionInfo::real("nlp_scaling_max_gradient", 100, 0, inf,
                           "Scale a function whose gradient's max norm exceeds this"),
          OptionInfo::real("nlp_scaling_min_value", 1e-8, 0, inf, "Smallest scaling factor"),
          OptionInfo::real("obj_scaling_factor", 1, -inf, inf, "Factor on the objective"),
          // Line search.
          OptionInfo::integer("max_soc", 4, 0, int_max,
                              "Maximum second-order corrections per step"),
          OptionInfo::real("kappa_soc", 0.99, 0, inf, "Required infeasibility decrease of a SOC"),
          OptionInfo::real("alpha_red_factor", 0.5, 0, 1, "Backtracking factor of the step"),
          OptionInfo::real("alpha_min_frac", 0.05, 0, 1, "Safety factor of the minimal step"),
          OptionInfo::real("theta_max_fact", 1e4, 0, inf, "Filter's upper bound on infeasibility"),
          OptionInfo::real("theta_min_fact", 1e-4, 0, inf, "Switching rule's infeasibility level"),
          OptionInfo::real("eta_phi", 1e-8, 0, 0.5, "Armijo relaxation factor"),
          OptionInfo::real("delta", 1, 0, inf, "Switching rule's multiplier"),
          OptionInfo::real("s_phi", 2.3, 1, inf, "Switching rule's exponent of the objective"),
          OptionInfo::real("s_theta", 1.1, 1, inf,
                           "Switching rule's exponent of the infeasibility"),
          OptionInfo::real("gamma_phi", 1e-8, 0, 1, "Filter's margin on the barrier objective"),
          OptionInfo::real("gamma_theta", 1e-5, 0, 1, "Filter's margin on the infeasibility"),
          OptionInfo::real("kappa_sigma", 1e10, 1, inf, "Bound multipliers' safeguard factor"),
          OptionInfo::integer("watchdog_shortened_iter_trigger", 10, 0, int_max,
                              "Shortened steps in a row that start the watchdog (0: off)"),
          OptionInfo::integer("max_filter_resets", 5, 0, int_max,
                              "0 turns off Ipopt's filter reset heuristic (the filter is cleared "
                              "when in filter_reset_trigger successive iterations the last "
                              "rejected trial step was rejected by the filter); like Ipopt's, "
                              "the resets are not counted against it"),
          OptionInfo::integer("filter_reset_trigger", 5, 1, int_max,
                              "Successive iterations that trigger a filter reset"),
          OptionInfo::integer("watchdog_trial_iter_max", 3, 1, int_max,
                              "Watchdog iterations before it backtracks"),
          // Inertia correction.
          OptionInfo::real("first_hessian_perturbation", 1e-4, 0, inf, "First delta_w tried"),
          OptionInfo::real("min_hessian_perturbation", 1e-20, 0, inf, "Smallest delta_w"),
          OptionInfo::real("max_hessian_perturbation", 1e20, 0, inf, "Largest delta_w"),
          OptionInfo::real("perturb_inc_fact_first", 100, 1, inf, "First increase of delta_w"),
          OptionInfo::real("perturb_inc_fact", 8, 1, inf, "Later increases of delta_w"),
          OptionInfo::real("perturb_dec_fact", 1.0 / 3.0, 0, 1, "Decrease of delta_w"),
          OptionInfo::real("jacobian_regularization_value", 1e-8, 0, inf,
                           "delta_c = value * mu^exponent for rank-deficient rows"),
          OptionInfo::real("jacobian_regularization_exponent", 0.25, 0, inf,
                           "See jacobian_regularization_value"),
          // Restoration.
          // Ipopt's default is 0.9999. Off here: on the rappelling climb and the gap's first
          // stage its steps (alpha about 1e-3) led to worse ends (docs/riccati.md).
          OptionInfo::real("soft_resto_pderror_reduction_factor", 0, 0, inf,
                           "Soft restoration: the primal-dual error must fall by this factor "
                           "(0: no soft restoration phase; Ipopt's default is 0.9999)"),
          OptionInfo::integer("max_soft_resto_iters", 10, 0, int_max,
                              "Soft restoration steps in a row before a restoration phase"),
          OptionInfo::real("required_infeasibility_reduction", 0.9, 0, 1,
                           "Restoration ends when the infeasibility fell by this factor"),
          OptionInfo::real("resto_penalty_parameter", 1000, 0, inf,
                           "rho: weight of the row relaxations in the restoration problem"),
          OptionInfo::integer("max_resto_iter", 3000, 0, int_max,
                              "Maximum iterations of one restoration phase"),
          OptionInfo::real("constr_mult_reset_threshold", 0, 0, inf,
                           "After restoration the row multipliers are a least-squares estimate "
                           "if it is at most this, else 0 (0: always 0)"),
          OptionInfo::real("bound_mult_reset_threshold", 1000, 0, inf,
                           "After restoration bound multipliers above this start over at 1"),
          OptionInfo::choice("start_with_resto", {"no", "yes"},
                             "yes: the first iteration is a restoration phase"),
          OptionInfo::choice("resto_relax_dynamics", {"yes", "no"},
                             "yes: the restoration phase relaxes the dynamics rows too, as Ipopt "
                             "relaxes every row; no: it keeps them exact"),
          OptionInfo::choice("resto_second_level", {"yes", "no"},
                             "yes: where the restoration phase's line search fails, p and n "
                             "are reset at the current point as in Ipopt's second-level "
                             "restoration; no: the phase fails there"),
          // Ipopt 3.11 (Debian 12's, the reference of the tests) differentiates its proximity
          // term zeta/2 |D_R (x - x_R)|^2 with D_R where D_R^2 belongs (RestoIpoptNLP::grad_f
          // and h; later versions use D_R^2). With that form the first restoration step on the
          // cart-pole is Ipopt's to 1.6e-11, with the exact one 5 % off.
          OptionInfo::choice("resto_proximity_form", {"ipopt-3.11", "exact"},
                             "The restoration phase's proximity term in its gradient and "
                             "Hessian: ipopt-3.11: weighted by D_R, as Ipopt 3.11; exact: by "
                             "D_R^2, the derivatives of the term (as Ipopt 3.14)"),
          // Linear algebra and output.
          OptionInfo::choice("kkt_solver", {"riccati", "dense"},
                             "riccati: the stage recursion; dense: the whole KKT matrix, "
                             "eigendecomposed (small problems, checks)"),
          // A row whose control part is that small against its own state part (a terminal
          // constraint pushed back through a nearly singular B, e.g. at the brachistochrone's
          // v = 0) is better a state constraint of the stage before than eliminated through a
          // tiny pivot whose gains swamp the cost-to-go.
          OptionInfo::real("rank_tol", 1e-8, 0, 1,
                           "Relative pivot below which a stage row has no rank in the controls"),
          OptionInfo::real("pivot_tol", 5e-16, 0, 1,
                           "A reduced Hessian's j-th Cholesky pivot at most this times j times "
                           "its own diagonal entry fails the inertia test"),
          OptionInfo::real("lu_pivot_threshold", 0.1, 1e-6, 1,
                           "The stage rows' elimination pivots on the column of least "
                           "curvature among entries of at least this times the largest "
                           "(1: the largest entry)"),
          // Pushed back, a fixed final state is eliminated through pivots of order dt^j, and
          // the multipliers lose as many digits (B1 at N = 3200 stalls on that).
          // Ipopt's meaning: each solve is refined at least min and at most max times, and
          // stops before that when a correction does not lower the residual by 0.9, or (after
          // min steps) when the residual relative to the right-hand side is at most
          // refinement_tol (belay's own measure: Ipopt's residual_ratio_max differs). Ipopt's
          // min is 1; 0 here, since at refinement_tol 1e-15 only an exact solve is not refined.
          OptionInfo::integer(
              "min_refinement_steps", 0, 0, 100,
              "Iterative refinement steps per solve, at least (richardson; Ipopt: 1)"),
          OptionInfo::integer("max_refinement_steps", 10, 0, 100,
                              "Iterative refinement steps (gmres: solves) per solve, at most"),
          OptionInfo::real("refinement_tol", 1e-15, 0, 1,
                           "Refinement stops at this relative KKT residual (after "
                           "min_refinement_steps)"),
          // belay's own (LAPACK's dgerfs and MUMPS's refinement stop the same way): at a few
          // eps of backward error a solve is as exact as round-off lets K s be evaluated, and
          // refinement only shuffles the residual (B4 n = 16: 303 GMRES solves without the
          // test, 111 with it, the same iterates; docs/riccati.md).
          OptionInfo::real("refinement_backward_tol", 1e-15, 0, 1,
                           "GMRES refinement also stops once the solve's componentwise "
                           "backward error (Oettli-Prager: max |r_i| / (|K| |s| + |rhs|)_i) is "
                           "at most this (0: not tested)"),
          // belay's own. GMRES (right-preconditioned by the factorization) converges where
          // plain refinement cannot: a rank decision of the recursion makes its inverse that of
          // a nearby matrix, and the KKT matrix's condition near a solution magnifies round-off
          // the same way (docs/riccati.md, "Refinement by GMRES").
          OptionInfo::choice("refinement_method", {"gmres", "richardson"},
                             "gmres: GMRES preconditioned by the factorization, at most "
                             "max_refinement_steps solves; richardson: Ipopt's iterative "
                             "refinement"),
          OptionInfo::choice("terminal_rows", {"auto", "border", "push"},
                             "border: the last stage's rows get their multipliers from a Schur "
                             "complement beside the recursion; push: pushed back through the "
                             "dynamics like other state rows; auto: push when the first "
                             "factorization shows that the stage before eliminates them all, "
                             "border otherwise"),
          OptionInfo::real("weak_row_tol", 0, 0, 1,
                           "State rows that the controls of the stage before reach only this "
                           "weakly (relative to their states; a foot's touch-down) get their "
                           "multipliers from a Schur complement beside the recursion, like "
                           "terminal_rows: border (0: none)"),
          OptionInfo::choice("equality_rows", {"hard", "augmented", "auto"},
                             "hard: the stage recursion eliminates them (rank decisions in u); "
                             "augmented: also condensed as penalties 1/augmented_delta, their "
                             "multipliers iterated to the exact Newton step, where that system "
                             "is positive definite; auto: augmented only after a hard solve "
                             "left a relative residual above 1e-8"),
          OptionInfo::real("augmented_delta", 1e-10, 1e-14, 1,
                           "The penalty's delta for equality_rows: augmented (scaled rows)"),
          // belay's own: which bound cuts the step is what a slow phase of short steps needs
          // explained (docs/rappelling.md measured with it), and Ipopt's log does not say.
          OptionInfo::choice("print_step_limit", {"no", "yes"},
                             "Before each iteration's line, the bounds that limit its step "
                             "(fraction to the boundary) most: variable or row, stage, value, "
                             "bound and step"),
          // belay's own: the recursion and its sweeps are sequential over the stages, but the
          // products with K, the residuals and the QP's assembly are stage by stage independent
          // (docs/riccati.md, "Threads").
          OptionInfo::integer("threads", 1, 1, 64,
                              "Threads for the KKT solve's stage-by-stage work (products with "
                              "the KKT matrix, residuals, the stage QP's assembly); the same "
                              "iterates for any number"),
          OptionInfo::integer(
              "print_level", 5, 0, 12,
              "0: silent; 5: one log line per iteration; 8: also every factorization; 9: also "
              "every solve's KKT residual"),
      });
  return table;
}

namespace detail {

namespace {
double real(const nlp::OptionMap& o, const char* name) {
  return std::get<double>(o.at(name));
}
int integer(const nlp::OptionMap& o, const char* name) {
  return static_cast<int>(std::get<long>(o.at(name)));
}
const std::string& text(const nlp::OptionMap& o, const char* name) {
  return std::get<std::string>(o.at(name));
}
}  // namespace

Settings read_settings(const nlp::OptionMap& o) {
  Settings s{};
  s.tol = real(o, "tol");
  s.dual_inf_tol = real(o, "dual_inf_tol");
  s.constr_viol_tol = real(o, "constr_viol_tol");
  s.compl_inf_tol = real(o, "compl_inf_tol");
  s.acceptable_tol = real(o, "acceptable_tol");
  s.acceptable_dual_inf_tol = real(o, "acceptable_dual_inf_tol");
  s.acceptable_constr_viol_tol = real(o, "acceptable_constr_viol_tol");
  s.acceptable_compl_inf_tol = real(o, "acceptable_compl_inf_tol");
  s.acceptable_iter = integer(o, "acceptable_iter");
  s.max_iter = integer(o, "max_iter");
  s.max_cpu_time = real(o, "max_cpu_time");
  s.mu_init = real(o, "mu_init");
  s.mu_min = real(o, "mu_min");
  s.mu_max = real(o, "mu_max");
  s.barrier_tol_factor = real(o, "barrier_tol_factor");
  s.mu_linear_decrease_factor = real(o, "mu_linear_decrease_factor");
  s.mu_superlinear_decrease_power = real(o, "mu_superlinear_decrease_power");
  s.tau_min = real(o, "tau_min");
  s.bound_push = real(o, "bound_push");
  s.bound_frac = real(o, "bound_frac");
  s.slack_bound_push = real(o, "slack_bound_push");
  s.slack_bound_frac = real(o, "slack_bound_frac");
  s.bound_mult_init_val = real(o, "bound_mult_init_val");
  s.constr_mult_init_max = real(o, "constr_mult_init_max");
  s.bound_relax_factor = real(o, "bound_relax_factor");
  s.warm_start_init_point = text(o, "warm_start_init_point") == "yes";
  s.warm_start_bound_push = real(o, "warm_start_bound_push");
  s.warm_start_mult_bound_push = real(o, "warm_start_mult_bound_push");
  s.gradient_scaling = text(o, "nlp_scaling_method") == "gradient-based";
  s.nlp_scaling_max_gradient = real(o, "nlp_scaling_max_gradient");
  s.nlp_scaling_min_value = real(o, "nlp_scaling_min_value");
  s.obj_scaling_factor = real(o, "obj_scaling_factor");
  s.max_soc = integer(o, "max_soc");
  s.kappa_soc = real(o, "kappa_soc");
  s.alpha_red_factor = real(o, "alpha_red_factor");
  s.alpha_min_frac = real(o, "alpha_min_frac");
  s.theta_max_fact = real(o, "theta_max_fact");
  s.theta_min_fact = real(o, "theta_min_fact");
  s.eta_phi = real(o, "eta_phi");
  s.delta = real(o, "delta");
  s.s_phi = real(o, "s_phi");
  s.s_theta = real(o, "s_theta");
  s.gamma_phi = real(o, "gamma_phi");
  s.gamma_theta = real(o, "gamma_theta");
  s.kappa_sigma = real(o, "kappa_sigma");
  s.watchdog_shortened_iter_trigger = integer(o, "watchdog_shortened_iter_trigger");
  s.watchdog_trial_iter_max = integer(o, "watchdog_trial_iter_max");
  s.max_filter_resets = integer(o, "max_filter_resets");
  s.filter_reset_trigger = integer(o, "filter_reset_trigger");
  s.first_hessian_perturbation = real(o, "first_hessian_perturbation");
  s.min_hessian_perturbation = real(o, "min_hessian_perturbation");
  s.max_hessian_perturbation = real(o, "max_hessian_perturbation");
  s.perturb_inc_fact_first = real(o, "perturb_inc_fact_first");
  s.perturb_inc_fact = real(o, "perturb_inc_fact");
  s.perturb_dec_fact = real(o, "perturb_dec_fact");
  s.jacobian_regularization_value = real(o, "jacobian_regularization_value");
  s.jacobian_regularization_exponent = real(o, "jacobian_regularization_exponent");
  s.required_infeasibility_reduction = real(o, "required_infeasibility_reduction");
  s.resto_penalty_parameter = real(o, "resto_penalty_parameter");
  s.soft_resto_pderror_reduction_factor = real(o, "soft_resto_pderror_reduction_factor");
  s.max_soft_resto_iters = integer(o, "max_soft_resto_iters");
  s.max_resto_iter = integer(o, "max_resto_iter");
  s.resto_relax_dynamics = text(o, "resto_relax_dynamics") == "yes";
  s.start_with_resto = text(o, "start_with_resto") == "yes";
  s.resto_second_level = text(o, "resto_second_level") == "yes";
  s.resto_proximity_exact = text(o, "resto_proximity_form") == "exact";
  s.constr_mult_reset_threshold = real(o, "constr_mult_reset_threshold");
  s.bound_mult_reset_threshold = real(o, "bound_mult_reset_threshold");
  s.kkt_solver = text(o, "kkt_solver");
  s.min_refinement_steps = integer(o, "min_refinement_steps");
  s.max_refinement_steps = integer(o, "max_refinement_steps");
  s.refinement_tol = real(o, "refinement_tol");
  s.refinement_backward_tol = real(o, "refinement_backward_tol");
  s.refinement_gmres = text(o, "refinement_method") == "gmres";
  if (s.min_refinement_steps > s.max_refinement_steps)
    throw nlp::OptionError("min_refinement_steps", "riccati option 'min_refinement_steps' (" +
                                                       std::to_string(s.min_refinement_steps) +
                                                       ") is larger than max_refinement_steps (" +
                                                       std::to_string(s.max_refinement_steps) +
                                                       ")");
  s.rank_tol = real(o, "rank_tol");
  s.pivot_tol = real(o, "pivot_tol");
  s.lu_pivot_threshold = real(o, "lu_pivot_threshold");
  s.weak_row_tol = real(o, "weak_row_tol");
  const std::string terminal = text(o, "terminal_rows");
  s.terminal_rows = terminal == "border" ? Settings::Terminal::border
                    : terminal == "push" ? Settings::Terminal::push
                                         : Settings::Terminal::automatic;
  const std::string rows = text(o, "equality_rows");
  s.equality_rows = rows == "hard"        ? Settings::Rows::hard
                    : rows == "augmented" ? Settings::Rows::augmented
                                          : Settings::Rows::automatic;
  s.augmented_delta = real(o, "augmented_delta");
  s.print_level = integer(o, "print_level");
  s.print_step_limit = text(o, "print_step_limit") == "yes";
  s.threads = integer(o, "threads");
  return s;
}

}  // namespace detail

}  // namespace belay::riccati
