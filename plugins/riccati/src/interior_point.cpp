// The interior-point method: Ipopt's algorithm (Wächter & Biegler 2006) on global vectors, with
// every Newton system handed to a stage KKT solver through StageMap.
//
// Variables and their bounds: x (n); fixed variables (x_lb == x_ub) stay at their value through
// hard rows. Rows: equality and dynamics rows c(x) = 0; inequality rows d(x) - s = 0 with a slack
// s in the rows' bounds. Everything below is in the scaled problem (objective factor df, row
// factors dg); the log and the result are unscaled.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "belay/nlp/structure.hpp"
#include "belay/nlp/timed_problem.hpp"
#include "belay/nlp/violation.hpp"
#include "belay/riccati/solver.hpp"
#include "belay/stageqp/dense.hpp"
#include "belay/stageqp/riccati.hpp"
#include "method.hpp"

namespace belay::riccati {

namespace detail {

namespace {
// Adds the seconds from its construction to the end of its scope to `into`, whichever way the
// scope is left.
class AddElapsed {
 public:
  explicit AddElapsed(double& into) : into_(into) {}
  AddElapsed(const AddElapsed&) = delete;
  AddElapsed& operator=(const AddElapsed&) = delete;
  ~AddElapsed() {
    into_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }

 private:
  double& into_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};
}  // namespace

// ------------------------------------------------------------------------------------------------
// Setup

std::unique_ptr<stageqp::KktSolver> Method::make_kkt(const stageqp::StageQp& shape) const {
  if (o_.kkt_solver == "riccati")
    return std::make_unique<stageqp::RiccatiSolver>(
        shape, stageqp::RiccatiOptions{.rank_tol = o_.rank_tol,
                                       .pivot_tol = o_.pivot_tol,
                                       .lu_pivot_threshold = o_.lu_pivot_threshold,
                                       .border_last_rows = border_rows_,
                                       .weak_row_tol = o_.weak_row_tol});
  return std::make_unique<stageqp::DenseKktSolver>(shape);  // its own tolerances
}

void Method::classify() {
  x_lb_.resize(z(n_));
  x_ub_.resize(z(n_));
  g_lb_.resize(z(m_));
  g_ub_.resize(z(m_));
  p_.bounds(x_lb_, x_ub_, g_lb_, g_ub_);
  xl_.resize(n_);
  xu_.resize(n_);
  has_l_.assign(z(n_), false);
  has_u_.assign(z(n_), false);
  fixed_.assign(z(n_), false);
  for (int j = 0; j < n_; ++j) {
    const double l = x_lb_[z(j)], u = x_ub_[z(j)];
    if (l > u)
      throw std::invalid_argument("variable " + std::to_string(j) + " has lower bound " +
                                  std::to_string(l) + " above its upper bound " +
                                  std::to_string(u));
    if (l == u) {
      fixed_[z(j)] = true;
      xl_[j] = xu_[j] = l;
      continue;
    }
    has_l_[z(j)] = std::isfinite(l);
    has_u_[z(j)] = std::isfinite(u);
    xl_[j] = has_l_[z(j)] ? l - o_.bound_relax_factor * std::max(1.0, std::abs(l)) : -inf;
    xu_[j] = has_u_[z(j)] ? u + o_.bound_relax_factor * std::max(1.0, std::abs(u)) : inf;
  }
  // Rows: dynamics rows by the stage structure, the others by their bounds.
  kind_.assign(z(m_), RowKind::inequality);
  std::vector<bool> dyn(z(m_), false);
  for (int k = 0; k < s_.n_stages(); ++k)
    for (int r : s_.stage(k).dynamics_rows) dyn[z(r)] = true;
  slack_.assign(z(m_), -1);
  for (int i = 0; i < m_; ++i) {
    if (g_lb_[z(i)] > g_ub_[z(i)])
      throw std::invalid_argument("row " + std::to_string(i) + " has lower bound above upper");
    if (g_lb_[z(i)] == g_ub_[z(i)]) {
      kind_[z(i)] = dyn[z(i)] ? RowKind::dynamics : RowKind::equality;
    } else {
      kind_[z(i)] = dyn[z(i)] ? RowKind::dynamics : RowKind::inequality;  // dynamics: refused
      if (!dyn[z(i)]) {
        slack_[z(i)] = ms_++;
        slack_row_.push_back(i);
      }
    }
  }
  map_ = std::make_unique<detail::StageMap>(s_, kind_, fixed_);
  if (o_.threads > 1) {
    threads_ = std::make_unique<stageqp::StageThreads>(o_.threads);
    map_->set_threads(threads_.get());
  }
  blocks_ = s_.make_blocks();
}

bool Method::eval_values(const VectorXd& x, double& f, VectorXd& g) {
  std::span<const double> xs = cs(x);
  if (!p_.eval_f(xs, f) || !std::isfinite(f)) return false;
  g.resize(m_);
  return p_.eval_g(xs, ms(g));
}

bool Method::eval_derivatives() {
  grad_.resize(n_);
  if (!p_.eval_grad_f(cs(x_), ms(grad_))) return false;
  bool ok = false;
  {
    const AddElapsed timer(stage_eval_time_);
    VectorXd& lam = lam_;
    lam = dg_.cwiseProduct(y_);
    ok = s_.eval_jacobians(cs(x_), blocks_) && s_.eval_hessians(cs(x_), df_, cs(lam), blocks_);
  }
  ++n_stage_jac_;
  ++n_stage_hess_;
  return ok;
}

// Gradient-based scaling as Ipopt's: at the starting point as given, before its push into the
// bounds (Ipopt evaluates the user's point; at the pushed one the factors differ, and with them
// every step: on the short jump the first step by 1e-4 relative). Where the given point cannot
// be evaluated, the pushed one (x_) serves.
void Method::compute_scaling(const VectorXd& start) {
  df_ = o_.obj_scaling_factor;
  dg_ = VectorXd::Ones(m_);
  if (!o_.gradient_scaling) return;
  VectorXd grad(n_);
  const VectorXd* at = &start;
  if (!p_.eval_grad_f(cs(*at), ms(grad)) || !grad.allFinite() ||
      !s_.eval_jacobians(cs(*at), blocks_)) {
    at = &x_;
    if (!p_.eval_grad_f(cs(*at), ms(grad)))
      throw std::runtime_error(
          "the objective's gradient cannot be evaluated at the starting point");
    if (!s_.eval_jacobians(cs(*at), blocks_))
      throw std::runtime_error("the constraint Jacobian cannot be evaluated at the starting point");
  }
  const double gmax = o_.nlp_scaling_max_gradient;
  const double gn = grad.lpNorm<Eigen::Infinity>();
  if (gn > gmax) df_ *= std::max(o_.nlp_scaling_min_value, gmax / gn);
  VectorXd rmax = VectorXd::Zero(m_);
  for (int k = 0; k < s_.n_stages(); ++k) {
    const nlp::StageInfo& in = s_.stage(k);
    const nlp::StageBlocks& b = blocks_[z(k)];
    for (std::size_t i = 0; i < in.dynamics_rows.size(); ++i)
      rmax[in.dynamics_rows[i]] =
          std::max(rmax[in.dynamics_rows[i]],
                   b.dynamics_jacobian.row(static_cast<Eigen::Index>(i)).lpNorm<Eigen::Infinity>());
    for (std::size_t i = 0; i < in.rows.size(); ++i)
      rmax[in.rows[i]] =
          std::max(rmax[in.rows[i]],
                   b.g_jacobian.row(static_cast<Eigen::Index>(i)).lpNorm<Eigen::Infinity>());
  }
  int scaled = 0;
  for (int i = 0; i < m_; ++i)
    if (rmax[i] > gmax) {
      dg_[i] = std::max(o_.nlp_scaling_min_value, gmax / rmax[i]);
      ++scaled;
    }
  if (o_.print_level >= 8) {
    char buf[200];
    std::snprintf(
        buf, sizeof buf,
        "objective scaling factor = %.17g (gradient at the %s); %d of %d rows scaled\n", df_,
        at == &start ? "starting point before its push into the bounds" : "pushed starting point",
        scaled, m_);
    say(buf);
  }
}

// Ipopt's push of a point into its bounds (bound_push, bound_frac).
static double push_into(double v, double l, double u, bool hl, bool hu, double k1, double k2) {
  if (hl && hu) {
    const double pl = std::min(k1 * std::max(1.0, std::abs(l)), k2 * (u - l));
    const double pu = std::min(k1 * std::max(1.0, std::abs(u)), k2 * (u - l));
    return std::min(std::max(v, l + pl), u - pu);
  }
  if (hl) return std::max(v, l + k1 * std::max(1.0, std::abs(l)));
  if (hu) return std::min(v, u - k1 * std::max(1.0, std::abs(u)));
  return v;
}

void Method::init_point(const nlp::Point* warm, VectorXd& start) {
  x_.resize(n_);
  if (warm) {
    for (int j = 0; j < n_; ++j) x_[j] = warm->x[z(j)];
  } else {
    std::vector<double> x0(z(n_));
    p_.initial_guess(x0);
    for (int j = 0; j < n_; ++j) x_[j] = x0[z(j)];
  }
  const bool warm_duals = warm && o_.warm_start_init_point;
  const double k1 = warm_duals ? o_.warm_start_bound_push : o_.bound_push;
  const double k2 = warm_duals ? o_.warm_start_bound_push : o_.bound_frac;
  start = x_;
  for (int j = 0; j < n_; ++j) {
    if (fixed_[z(j)]) start[j] = xl_[j];
    if (!std::isfinite(x_[j]))
      throw std::invalid_argument("the starting point's entry " + std::to_string(j) +
                                  " is not finite");
    if (fixed_[z(j)])
      x_[j] = xl_[j];
    else
      x_[j] = push_into(x_[j], xl_[j], xu_[j], has_l_[z(j)], has_u_[z(j)], k1, k2);
  }
}

void Method::init_slacks_and_multipliers(const nlp::Point* warm) {
  sl_.resize(ms_);
  su_.resize(ms_);
  has_sl_.assign(z(ms_), false);
  has_su_.assign(z(ms_), false);
  for (int j = 0; j < ms_; ++j) {
    const int i = slack_row_[z(j)];
    const double l = g_lb_[z(i)], u = g_ub_[z(i)];
    has_sl_[z(j)] = std::isfinite(l);
    has_su_[z(j)] = std::isfinite(u);
    sl_[j] =
        has_sl_[z(j)] ? dg_[i] * (l - o_.bound_relax_factor * std::max(1.0, std::abs(l))) : -inf;
    su_[j] =
        has_su_[z(j)] ? dg_[i] * (u + o_.bound_relax_factor * std::max(1.0, std::abs(u))) : inf;
  }
  s_slk_.resize(ms_);
  const bool warm_duals = warm && o_.warm_start_init_point && !warm->lam_x.empty();
  const double k1 = warm_duals ? o_.warm_start_bound_push : o_.slack_bound_push;
  const double k2 = warm_duals ? o_.warm_start_bound_push : o_.slack_bound_frac;
  for (int j = 0; j < ms_; ++j)
    s_slk_[j] = push_into(dg_[slack_row_[z(j)]] * g_[slack_row_[z(j)]], sl_[j], su_[j],
                          has_sl_[z(j)], has_su_[z(j)], k1, k2);
  const double z0 = o_.bound_mult_init_val;
  zl_ = VectorXd::Zero(n_);
  zu_ = VectorXd::Zero(n_);
  for (int j = 0; j < n_; ++j) {
    if (has_l_[z(j)]) zl_[j] = z0;
    if (has_u_[z(j)]) zu_[j] = z0;
  }
  vl_ = VectorXd::Zero(ms_);
  vu_ = VectorXd::Zero(ms_);
  for (int j = 0; j < ms_; ++j) {
    if (has_sl_[z(j)]) vl_[j] = z0;
    if (has_su_[z(j)]) vu_[j] = z0;
  }
  y_ = VectorXd::Zero(m_);
  if (warm_duals && !warm->lam_g.empty()) {
    // Unscaled multipliers into the scaled problem; bound multipliers pushed off zero.
    const double push = o_.warm_start_mult_bound_push;
    for (int i = 0; i < m_; ++i) y_[i] = warm->lam_g[z(i)] * df_ / dg_[i];
    for (int j = 0; j < n_; ++j) {
      const double l = warm->lam_x[z(j)] * df_;
      if (has_l_[z(j)]) zl_[j] = std::max(push, -l);
      if (has_u_[z(j)]) zu_[j] = std::max(push, l);
    }
    for (int j = 0; j < ms_; ++j) {
      const double yi = y_[slack_row_[z(j)]];
      if (has_sl_[z(j)]) vl_[j] = std::max(push, -yi);
      if (has_su_[z(j)]) vu_[j] = std::max(push, yi);
    }
  }
}

// ------------------------------------------------------------------------------------------------
// Newton systems

void Method::residual(const VectorXd& g, const VectorXd& s, VectorXd& c) const {
  c.resize(m_);
  for (int i = 0; i < m_; ++i) {
    const int j = slack_[z(i)];
    c[i] = j < 0 ? dg_[i] * (g[i] - g_lb_[z(i)]) : dg_[i] * g[i] - s[j];
  }
}

double Method::bound_barrier(double start, const VectorXd& x, const VectorXd& s, double mu) const {
  double phi = start;
  for (int j = 0; j < n_; ++j) {
    if (has_l_[z(j)]) phi -= mu * std::log(x[j] - xl_[j]);
    if (has_u_[z(j)]) phi -= mu * std::log(xu_[j] - x[j]);
  }
  for (int j = 0; j < ms_; ++j) {
    if (has_sl_[z(j)]) phi -= mu * std::log(s[j] - sl_[j]);
    if (has_su_[z(j)]) phi -= mu * std::log(su_[j] - s[j]);
  }
  return phi;
}

double Method::barrier(double f, const VectorXd& x, const VectorXd& s) const {
  return bound_barrier(df_ * f, x, s, mu_);
}

// The condensed terms for the current iterate and the current delta_w / delta_c:
// diag = Sigma_x + delta_w, qp_grad = grad phi_x, and per inequality row the slack's
// D = Sigma_s + delta_w; per equality row with delta_c > 0 the weight 1/delta_c.
void Method::build_condensed(bool with_hessian_terms) {
  diag_.resize(n_);
  qp_grad_.resize(n_);
  for (int j = 0; j < n_; ++j) {
    double d = delta_w_, gphi = df_ * grad_[j];
    if (with_hessian_terms) {
      if (has_l_[z(j)]) {
        const double gap = x_[j] - xl_[j];
        d += zl_[j] / gap;
        gphi -= mu_ / gap;
      }
      if (has_u_[z(j)]) {
        const double gap = xu_[j] - x_[j];
        d += zu_[j] / gap;
        gphi += mu_ / gap;
      }
    }
    diag_[j] = d;
    qp_grad_[j] = gphi;
  }
  row_weight_ = VectorXd::Zero(m_);
  sigma_s_.resize(ms_);
  for (int j = 0; j < ms_; ++j) {
    double sig = 0;
    if (has_sl_[z(j)]) sig += vl_[j] / (s_slk_[j] - sl_[j]);
    if (has_su_[z(j)]) sig += vu_[j] / (su_[j] - s_slk_[j]);
    sigma_s_[j] = sig + delta_w_;
    row_weight_[slack_row_[z(j)]] = sigma_s_[j];
  }
  if (soft_)
    for (int i = 0; i < m_; ++i)
      if (kind_[z(i)] == RowKind::equality) row_weight_[i] = 1.0 / delta_c_;
}

// Solves the factored system for the constraint right-hand side rhs_c (scaled row values, c or a
// second-order correction of it): the primal step (dx, ds) and the new multipliers yplus.
void Method::solve_direction(const VectorXd& rhs_c, VectorXd& dx, VectorXd& ds, VectorXd& yplus) {
  // grad phi_s per slack, and the linear terms of condensed rows.
  VectorXd& gphis = gphis_;
  for (int j = 0; j < ms_; ++j) {
    double gp = 0;
    if (has_sl_[z(j)]) gp -= mu_ / (s_slk_[j] - sl_[j]);
    if (has_su_[z(j)]) gp += mu_ / (su_[j] - s_slk_[j]);
    gphis[j] = gp;
  }
  row_shift_ = VectorXd::Zero(m_);
  for (int j = 0; j < ms_; ++j) {
    const int i = slack_row_[z(j)];
    row_shift_[i] = sigma_s_[j] * rhs_c[i] + gphis[j];
  }
  ybar_ = y_;
  assemble_vectors(rhs_c);
  // A residual left after refinement means the recursion pushed back rows whose small control
  // part mattered (rank_tol too coarse for this problem's scales): factor again with a finer
  // tolerance, kept for the rest of the solve, as long as that gives the right inertia.
  double res = solve_refined_logged();
  // A finer tolerance that did not help three times in a row is not tried again: on the jump
  // nearly every solve leaves a residual above 1e-10 that no rank decision removes, and each
  // futile trial cost two more factorizations.
  auto* ric = dynamic_cast<stageqp::RiccatiSolver*>(kkt_);
  while (ric && !soft_ && res > 1e-10 && ric->options().rank_tol > 1e-14 && rank_futile_ < 3) {
    stageqp::RiccatiOptions ro = ric->options();
    const double coarse = ro.rank_tol;
    ro.rank_tol = std::max(1e-14, coarse * 1e-2);
    ric->set_options(ro);
    sys(shape_).saved = *sol_;
    if (factor_system().inertia != stageqp::Inertia::correct) {
      ro.rank_tol = coarse;
      ric->set_options(ro);
      factor_system();  // for the second-order corrections' solves
      *sol_ = sys(shape_).saved;
      ++rank_futile_;
      break;
    }
    const double finer = solve_refined();
    if (!(finer < 0.1 * res)) {  // the coarse decision stands for later factorizations
      ro.rank_tol = coarse;
      ric->set_options(ro);
      if (!(finer < res))
        *sol_ = sys(shape_).saved;  // (the finer factorization serves the corrections)
      else
        res = finer;
      ++rank_futile_;
      break;
    }
    if (o_.print_level >= 8)
      say("  residual " + std::to_string(res) + " -> " + std::to_string(finer) + ": rank_tol " +
          std::to_string(ro.rank_tol) + "\n");
    ++n_rank_refinements_;
    rank_futile_ = 0;
    res = finer;
  }
  if (augmented_) res = std::max(res, augmented_multipliers(rhs_c));
  // The accuracy of the Newton steps, for the summary: steps determined only to 1e-6 make a
  // non-convex solve's path depend on rounding (docs/riccati.md, the rappelling scenarios).
  last_residual_ = res;
  ++n_solves_;
  if (!(res <= 1e-8)) ++n_inaccurate_solves_;
  if (!(res <= worst_residual_)) worst_residual_ = res;
  dx.resize(n_);
  yplus = y_;
  fixed_mult_.assign(z(n_), 0.0);
  map_->extract(*sol_, cs(dg_), shape_, ms(dx), ms(yplus), fixed_mult_);
  // Condensed rows: their slack steps and multipliers from J dx.
  VectorXd& jdx = jdx_;
  map_->jacobian_times(blocks_, cs(dx), ms(jdx));
  ds.resize(ms_);
  for (int j = 0; j < ms_; ++j) {
    const int i = slack_row_[z(j)];
    ds[j] = dg_[i] * jdx[i] + rhs_c[i];
    yplus[i] = sigma_s_[j] * ds[j] + gphis[j];
  }
  if (soft_)
    for (int i = 0; i < m_; ++i)
      if (kind_[z(i)] == RowKind::equality)
        yplus[i] = ybar_[i] + (dg_[i] * jdx[i] + rhs_c[i]) / delta_c_;
}

// Augmented rows: the penalized system's solution misses each equality row by delta times its
// multiplier's change. Moves ybar_ and *sol_ to the exact Newton step's; returns the rows' miss
// left (relative to the right-hand side).
double Method::augmented_multipliers(const VectorXd& rhs_c) {
  // The rows' miss is affine in ybar, r(ybar) = J dx(ybar) + c, and the method of multipliers
  // (ybar += r / delta) is Richardson's iteration on A ybar = b with A = J K_delta^-1 J' / delta
  // symmetric positive definite (K_delta, the penalized Hessian on the dynamics' null space, is
  // what the recursion found positive definite). Its eigenvalues s / (s + delta) cluster at 1
  // except for nearly dependent rows: conjugate gradients, one homogeneous solve per step.
  const double scale = 1 + rhs_c.lpNorm<Eigen::Infinity>();
  VectorXd jdx(m_);
  auto miss_of = [&](bool with_c, VectorXd& r) {
    VectorXd d(n_), yp = y_;
    fixed_mult_.assign(z(n_), 0.0);
    map_->extract(*sol_, cs(dg_), shape_, ms(d), ms(yp), fixed_mult_);
    map_->jacobian_times(blocks_, cs(d), ms(jdx));
    r = VectorXd::Zero(m_);
    for (int i = 0; i < m_; ++i)
      if (kind_[z(i)] == RowKind::equality) r[i] = dg_[i] * jdx[i] + (with_c ? rhs_c[i] : 0.0);
    return r.lpNorm<Eigen::Infinity>() / scale;
  };
  auto axpy = [](stageqp::QpSolution& acc, double a, const stageqp::QpSolution& v) {
    for (std::size_t k = 0; k < acc.x.size(); ++k) acc.x[k] += a * v.x[k];
    for (std::size_t k = 0; k < acc.u.size(); ++k) acc.u[k] += a * v.u[k];
    for (std::size_t k = 0; k < acc.lambda.size(); ++k) acc.lambda[k] += a * v.lambda[k];
    for (std::size_t k = 0; k < acc.nu.size(); ++k) acc.nu[k] += a * v.nu[k];
    acc.p += a * v.p;
  };
  VectorXd r, rp;
  double miss = miss_of(true, r);
  VectorXd rho = r / delta_c_, pdir = rho, ap;
  double rr = rho.squaredNorm();
  stageqp::QpSolution acc = *sol_;
  const VectorXd zero_n = VectorXd::Zero(n_), zero_m = VectorXd::Zero(m_);
  VectorXd shift(m_);
  int passes = 0;
  for (; passes < 60 && miss > 1e-12; ++passes) {  // B1-B4 need 1, the climb 10-12
    shift = pdir;
    map_->assemble_vectors(blocks_, cs(zero_n), cs(shift), cs(dg_), cs(zero_m), shape_, *qp_);
    kkt_->solve(*qp_, *sol_);
    miss_of(false, rp);
    ap = -rp / delta_c_;
    const double pap = pdir.dot(ap);
    if (!(pap > 0)) break;
    const double alpha = rr / pap;
    ybar_ += alpha * pdir;
    axpy(acc, alpha, *sol_);
    rho -= alpha * ap;
    miss = delta_c_ * rho.lpNorm<Eigen::Infinity>() / scale;
    const double rr_new = rho.squaredNorm();
    pdir = rho + (rr_new / rr) * pdir;
    rr = rr_new;
  }
  *sol_ = acc;
  const double cg_miss = miss;
  miss = miss_of(true, r);
  if (o_.print_level >= 9) {
    char buf[160];
    std::snprintf(buf, sizeof buf,
                  "  augmented rows: %d CG steps, rows missed by %.2e (recurrence %.2e)\n", passes,
                  miss, cg_miss);
    say(buf);
  }
  assemble_vectors(rhs_c);  // the system's vectors for the step as computed
  return miss;
}

// h, b, g of the Newton system for rhs_c, row_shift_ holding the condensed inequality rows' terms;
// a condensed equality row's term is its multiplier estimate ybar_ plus rhs_c / delta_c.
void Method::assemble_vectors(const VectorXd& rhs_c) {
  if (soft_)
    for (int i = 0; i < m_; ++i)
      if (kind_[z(i)] == RowKind::equality) row_shift_[i] = ybar_[i] + rhs_c[i] / delta_c_;
  map_->assemble_vectors(blocks_, cs(qp_grad_), cs(row_shift_), cs(dg_), cs(rhs_c), shape_, *qp_);
}

// One solve of the factored stage QP with iterative refinement (as Ipopt refines MUMPS's
// solves): corrections from the KKT residual while it is above refinement_tol and keeps
// falling, at least min_refinement_steps and at most max_refinement_steps of them.
double Method::solve_refined_logged() {
  const double res = solve_refined();
  if (o_.print_level >= 9) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "  solve: relative KKT residual %.2e after refinement\n", res);
    say(buf);
  }
  return res;
}

double Method::solve_refined() {
  const AddElapsed timer(kkt_solve_time_);
  ++n_refined_solves_;
  kkt_->solve(*qp_, *sol_);
  System& sy = sys(shape_);
  stageqp::StageQp& rq = sy.rq;
  stageqp::QpSolution& corr = sy.corr;
  auto add = [](std::vector<VectorXd>& a, const std::vector<VectorXd>& b) {
    for (std::size_t i = 0; i < a.size(); ++i) a[i] += b[i];
  };
  const double rhs_size = 1 + stageqp::max_abs_rhs(*qp_);
  const double floor = o_.refinement_tol * rhs_size;
  if (o_.refinement_gmres && o_.max_refinement_steps > 0) {
    const stageqp::GmresRefiner::Outcome g =
        sy.gmres.refine(*qp_, *kkt_, *sol_, floor, o_.max_refinement_steps,
                        o_.refinement_backward_tol, sy.backward_seen);
    if (o_.refinement_backward_tol > 0) sy.backward_seen = true;  // |K| 1 is in the refiner
    n_gmres_solves_ += g.solves;
    if (o_.print_level >= 10) {
      char buf[160];
      if (o_.refinement_backward_tol > 0)
        std::snprintf(buf, sizeof buf,
                      "  gmres: residual %.2e -> %.2e, backward error %.2e -> %.2e in %d solves\n",
                      g.initial / rhs_size, g.residual / rhs_size, g.initial_backward, g.backward,
                      g.solves);
      else
        std::snprintf(buf, sizeof buf, "  gmres: residual %.2e -> %.2e in %d solves\n",
                      g.initial / rhs_size, g.residual / rhs_size, g.solves);
      say(buf);
    }
    return g.residual / rhs_size;
  }
  // refinement_method richardson: a correction is kept only if it lowers the residual by 0.9 (a
  // rank decision of the recursion makes its inverse that of a slightly different matrix, and
  // then a correction can make things worse); a rejected one shows that this factorization's
  // inverse is too far from the system's for refinement to converge, so the other solves with
  // it skip the steps beyond min_refinement_steps.
  stageqp::kkt_residual_rhs(*qp_, *sol_, rq, threads_.get());
  double res = stageqp::max_abs_rhs(rq);
  const int max_steps = sy.refinement_futile ? o_.min_refinement_steps : o_.max_refinement_steps;
  if (res > floor && max_steps < o_.max_refinement_steps) ++n_refine_skipped_;
  for (int it = 0; it < max_steps && (res > floor || it < o_.min_refinement_steps); ++it) {
    kkt_->solve(rq, corr);
    stageqp::QpSolution& trial = sy.trial;
    trial = *sol_;
    add(trial.x, corr.x);
    add(trial.u, corr.u);
    add(trial.lambda, corr.lambda);
    add(trial.nu, corr.nu);
    trial.p += corr.p;
    stageqp::kkt_residual_rhs(*qp_, trial, rq, threads_.get());
    const double next = stageqp::max_abs_rhs(rq);
    if (!(next < 0.9 * res)) {
      sy.refinement_futile = true;
      break;
    }
    std::swap(*sol_, trial);
    res = next;
  }
  return res / rhs_size;
}

void Method::dual_steps(const VectorXd& dx, const VectorXd& ds, VectorXd& dzl, VectorXd& dzu,
                        VectorXd& dvl, VectorXd& dvu) const {
  dual_steps_at(x_, s_slk_, mu_, dx, ds, dzl, dzu, dvl, dvu);
}

void Method::dual_steps_at(const VectorXd& x, const VectorXd& s, double mu, const VectorXd& dx,
                           const VectorXd& ds, VectorXd& dzl, VectorXd& dzu, VectorXd& dvl,
                           VectorXd& dvu) const {
  dzl = VectorXd::Zero(n_);
  dzu = VectorXd::Zero(n_);
  for (int j = 0; j < n_; ++j) {
    if (has_l_[z(j)]) {
      const double gap = x[j] - xl_[j];
      dzl[j] = (mu - zl_[j] * gap - zl_[j] * dx[j]) / gap;
    }
    if (has_u_[z(j)]) {
      const double gap = xu_[j] - x[j];
      dzu[j] = (mu - zu_[j] * gap + zu_[j] * dx[j]) / gap;
    }
  }
  dvl = VectorXd::Zero(ms_);
  dvu = VectorXd::Zero(ms_);
  for (int j = 0; j < ms_; ++j) {
    if (has_sl_[z(j)]) {
      const double gap = s[j] - sl_[j];
      dvl[j] = (mu - vl_[j] * gap - vl_[j] * ds[j]) / gap;
    }
    if (has_su_[z(j)]) {
      const double gap = su_[j] - s[j];
      dvu[j] = (mu - vu_[j] * gap + vu_[j] * ds[j]) / gap;
    }
  }
}

void Method::select_qp(Shape shape) {
  shape_ = shape;
  soft_ = shape != Shape::hard;
  System& sy = sys(shape);
  if (!sy.kkt) {
    sy.qp = map_->make_qp(shape);
    sy.sol = stageqp::make_solution(sy.qp);
    sy.kkt = make_kkt(sy.qp);
    // Refinement's buffers too, so that no later iteration makes them.
    sy.rq = map_->make_qp(shape);
    sy.corr = sy.trial = sy.saved = sy.sol;
    if (o_.refinement_gmres && o_.max_refinement_steps > 0) {
      sy.gmres = stageqp::GmresRefiner(sy.qp, o_.max_refinement_steps);
      sy.gmres.set_threads(threads_.get());  // (sizes the threads' product buffers)
    } else if (threads_) {
      stageqp::reserve_scratch(sy.qp, threads_.get());  // Ipopt's refinement's residuals
    }
  }
  qp_ = &sy.qp;
  kkt_ = sy.kkt.get();
  sol_ = &sy.sol;
}

stageqp::FactorInfo Method::factor_system() {
  sys(shape_).refinement_futile = false;
  sys(shape_).backward_seen = false;
  const AddElapsed timer(kkt_factor_time_);
  ++n_factorizations_;
  const stageqp::FactorInfo info = kkt_->factor(*qp_);
  if (o_.weak_row_tol > 0)
    if (const auto* ric = dynamic_cast<const stageqp::RiccatiSolver*>(kkt_))
      max_weak_rows_ = std::max(max_weak_rows_, ric->weak_border_rows());
  return info;
}

// The Newton system's factorization: the inertia decided on the hard rows (Ipopt's correction);
// with equality_rows: augmented, the same delta_w's system then also factored with the rows as a
// penalty (factor_augmented), for solves without rank decisions.
bool Method::factor_with_correction() {
  augmented_ = false;
  if (!factor_inertia_corrected()) return false;
  if (!terminal_decided_ && !soft_) decide_terminal_rows();
  if (o_.equality_rows == Settings::Rows::augmented && !soft_) factor_augmented();
  return true;
}

// The penalized system's own inertia test is not used: on nearly dependent rows (singular values
// near sqrt(delta)) it finds negative curvature that the hard rows exclude, and would add
// delta_w where Ipopt adds none. If it is not positive definite, the hard system stays selected
// (its factorization is kept in its own System).
bool Method::factor_augmented() {
  select_qp(Shape::soft);
  delta_c_ = o_.augmented_delta;
  build_condensed(true);
  map_->assemble_matrices(blocks_, {cs(diag_), cs(row_weight_), cs(dg_)}, shape_, *qp_);
  if (factor_system().inertia == stageqp::Inertia::correct) {
    augmented_ = true;
    ++n_augmented_;
    return true;
  }
  use_hard_rows();
  return false;
}

// Back to the hard system factored by factor_inertia_corrected (same delta_w).
void Method::use_hard_rows() {
  select_qp(Shape::hard);
  augmented_ = false;
  delta_c_ = 0;
  build_condensed(true);
}

// Ipopt's inertia correction (Wächter & Biegler 2006, Algorithm IC).
bool Method::factor_inertia_corrected() {
  auto use = [&](bool soft) { select_qp(soft ? Shape::soft : Shape::hard); };
  auto factor = [&]() {
    build_condensed(true);
    map_->assemble_matrices(blocks_, {cs(diag_), cs(row_weight_), cs(dg_)}, shape_, *qp_);
    return factor_system();
  };
  delta_w_ = 0;
  delta_c_ = 0;
  use(false);
  // After a system that needed delta_w the unperturbed trial nearly always fails (the jump: 533
  // of 540 times), which the recursion can then find at half the cost.
  if (std::exchange(needed_delta_w_, false)) kkt_->expect_wrong_inertia();
  stageqp::FactorInfo info = factor();
  if (info.inertia == stageqp::Inertia::correct) return true;
  if (info.inertia == stageqp::Inertia::rank_deficient) {
    delta_c_ =
        o_.jacobian_regularization_value * std::pow(mu_, o_.jacobian_regularization_exponent);
    use(true);
    ++n_delta_c_;
    if (regularization_notes_.empty())
      regularization_notes_ = "iteration " + std::to_string(iter_) + ": " + std::string(info.notes);
    info = factor();
    if (info.inertia == stageqp::Inertia::correct) return true;
  }
  delta_w_ = delta_w_last_ == 0
                 ? o_.first_hessian_perturbation
                 : std::max(o_.min_hessian_perturbation, o_.perturb_dec_fact * delta_w_last_);
  for (;;) {
    info = factor();
    if (o_.print_level >= 8)
      say("  factor: delta_w " + std::to_string(delta_w_) + " delta_c " + std::to_string(delta_c_) +
          ": " +
          (info.inertia == stageqp::Inertia::correct ? std::string("correct")
                                                     : std::string(info.notes)) +
          "\n");
    if (info.inertia == stageqp::Inertia::correct) {
      delta_w_last_ = delta_w_;
      needed_delta_w_ = true;
      return true;
    }
    if (info.inertia == stageqp::Inertia::rank_deficient && !soft_) {
      delta_c_ =
          o_.jacobian_regularization_value * std::pow(mu_, o_.jacobian_regularization_exponent);
      if (regularization_notes_.empty())
        regularization_notes_ =
            "iteration " + std::to_string(iter_) + ": " + std::string(info.notes);
      use(true);
      ++n_delta_c_;
      continue;
    }
    delta_w_ = raised_delta_w(delta_w_);
    if (delta_w_ > o_.max_hessian_perturbation) {
      delta_w_last_ = 0;  // as Ipopt's: the history is dropped with a failed correction
      return false;
    }
  }
}

// Ipopt's increase of delta_w for a wrong inertia (PDPerturbationHandler): by
// perturb_inc_fact_first when there is no history or the history is far below the current value
// (1e5 times), else by perturb_inc_fact.
double Method::raised_delta_w(double d) const {
  const bool first = delta_w_last_ == 0 || 1e5 * delta_w_last_ < d;
  return d * (first ? o_.perturb_inc_fact_first : o_.perturb_inc_fact);
}

// Pushed back, the last stage's rows cost nothing more than any stage's rows where the stage
// before eliminates them: through pivots of the same kind as its own rows'. Where they travel
// further back (fewer controls than rows, or rows that the controls reach only through several
// integrations) their pivots shrink by about dt per stage, which the border avoids at the price
// of ng_K sweeps per factorization and one more per solve (docs/stageqp.md).
void Method::decide_terminal_rows() {
  auto* ric = dynamic_cast<stageqp::RiccatiSolver*>(kkt_);
  const int K = s_.n_stages() - 1;
  if (!ric || ric->bordered_rows() == 0 || K < 1) {
    // Nothing to decide (no rows at K, another KKT solver), or this factorization fell back to
    // pushing them (a last stage convex only with its rows): decide at a later one.
    terminal_decided_ = !ric || K < 1 || qp_->dims(K).ng == 0;
    return;
  }
  terminal_decided_ = true;
  // Every system's solver (and those made later) follows border_rows_.
  auto use_border = [&](bool border) {
    border_rows_ = border;
    for (System& sy : sys_)
      if (auto* r = dynamic_cast<stageqp::RiccatiSolver*>(sy.kkt.get())) {
        stageqp::RiccatiOptions o = r->options();
        o.border_last_rows = border;
        r->set_options(o);
      }
  };
  const int own = ric->pushed_rows(K - 1);
  use_border(false);
  if (factor_system().inertia == stageqp::Inertia::correct && ric->pushed_rows(K - 1) == own) {
    if (o_.print_level >= 5) say("Terminal rows: pushed back (stage K-1 eliminates them)\n");
    return;
  }
  use_border(true);
  factor_system();  // the border's factorization again (it was correct)
  if (o_.print_level >= 5) say("Terminal rows: a border (they would be pushed past stage K-1)\n");
}

bool Method::direction() {
  if (!factor_with_correction()) return false;
  const int solves = n_solves_, inaccurate = n_inaccurate_solves_;
  const double worst = worst_residual_;
  auto solve_again = [&]() {  // the summary counts only the step taken
    n_solves_ = solves;
    n_inaccurate_solves_ = inaccurate;
    worst_residual_ = worst;
    solve_direction(c_, dx_, ds_, yplus_);
  };
  solve_direction(c_, dx_, ds_, yplus_);
  // equality_rows: auto — the penalized system only for a hard solve left inaccurate, and its
  // step instead if it is more accurate.
  if (o_.equality_rows == Settings::Rows::automatic && !soft_ && last_residual_ > 1e-8 &&
      factor_augmented()) {
    const double hard_residual = last_residual_;
    solve_again();
    if (!(last_residual_ < hard_residual)) {  // back to the hard step
      use_hard_rows();
      solve_again();
    }
  }
  dual_steps(dx_, ds_, dzl_, dzu_, dvl_, dvu_);
  return dx_.allFinite() && ds_.allFinite() && yplus_.allFinite();
}

double Method::fraction_to_boundary(const VectorXd& dx, const VectorXd& ds, double tau) const {
  double a = 1;
  for_each_bound_ahead(dx, ds, tau, [&a](double fraction, bool, int, double, double, double) {
    a = std::min(a, fraction);
  });
  return a;
}

double Method::dual_fraction_to_boundary(const VectorXd& dzl, const VectorXd& dzu,
                                         const VectorXd& dvl, const VectorXd& dvu,
                                         double tau) const {
  double a = 1;
  auto one = [&](const VectorXd& v, const VectorXd& d) {
    for (Eigen::Index j = 0; j < v.size(); ++j)
      if (d[j] < 0 && v[j] > 0) a = std::min(a, -tau * v[j] / d[j]);
  };
  one(zl_, dzl);
  one(zu_, dzu);
  one(vl_, dvl);
  one(vu_, dvu);
  return a;
}

// ------------------------------------------------------------------------------------------------
// Optimality

Method::Errors Method::errors(double mu) {
  Errors e;
  // Dual infeasibility: grad f + J' lambda - z_L + z_U (free variables), -y - v_L + v_U (slacks).
  VectorXd &lam = lam_, &jty = jty_;
  lam = dg_.cwiseProduct(y_);
  map_->jacobian_transpose_times(blocks_, cs(lam), ms(jty));
  double dual = 0, dual_u = 0;
  for (int j = 0; j < n_; ++j) {
    if (fixed_[z(j)]) continue;
    const double r = df_ * grad_[j] + jty[j] - zl_[j] + zu_[j];
    dual = std::max(dual, std::abs(r));
  }
  for (int j = 0; j < ms_; ++j) {
    const int i = slack_row_[z(j)];
    const double r = -y_[i] - vl_[j] + vu_[j];
    dual = std::max(dual, std::abs(r));
    dual_u = std::max(dual_u, std::abs(r) * dg_[i]);
  }
  e.dual = dual;
  e.dual_u = std::max(dual_u, dual) / df_;
  e.primal = c_.lpNorm<Eigen::Infinity>();
  e.viol_u = violation();
  double sum_z = 0;
  int n_z = 0;
  bound_complementarity(mu, e.compl_mu, e.compl0, sum_z, n_z);
  e.compl_u = e.compl0 / df_;
  error_scales(y_.lpNorm<1>(), sum_z, m_, n_z, e.sd, e.sc);
  return e;
}

void Method::bound_complementarity(double m, double& c_mu, double& c_0, double& sum_z,
                                   int& n_z) const {
  c_mu = 0, c_0 = 0;
  auto comp = [&](double gap, double mult) {
    c_mu = std::max(c_mu, std::abs(gap * mult - m));
    c_0 = std::max(c_0, std::abs(gap * mult));
    sum_z += std::abs(mult);
    ++n_z;
  };
  for (int j = 0; j < n_; ++j) {
    if (has_l_[z(j)]) comp(x_[j] - xl_[j], zl_[j]);
    if (has_u_[z(j)]) comp(xu_[j] - x_[j], zu_[j]);
  }
  for (int j = 0; j < ms_; ++j) {
    if (has_sl_[z(j)]) comp(s_slk_[j] - sl_[j], vl_[j]);
    if (has_su_[z(j)]) comp(su_[j] - s_slk_[j], vu_[j]);
  }
}

void Method::error_scales(double sum_y, double sum_z, int n_y, int n_z, double& sd, double& sc) {
  const double smax = 100;
  sd = std::max(smax, (sum_y + sum_z) / std::max(1, n_y + n_z)) / smax;
  sc = std::max(smax, sum_z / std::max(1, n_z)) / smax;
}

// ------------------------------------------------------------------------------------------------
// Filter line search (Wächter & Biegler 2006, §2.3 and A-5)

// Ipopt's rules: a trial point either (switching condition with theta <= theta_min) satisfies
// Armijo, or decreases theta or phi sufficiently, and then is acceptable to the filter. The filter
// is augmented unless the step is f-type (switching condition and Armijo both hold).
//
// Also Ipopt's filter reset heuristic (FilterLSAcceptor, not in the paper): when in
// filter_reset_trigger successive iterations the trial rejected last before the accepted one was
// rejected by the filter, the filter is emptied. On the climb, at an iterate 5 digits from
// Ipopt's, Ipopt's line search took a step where this one's found none and went to restoration:
// Ipopt had just reset its filter of 22 entries. Ipopt never counts its resets against
// max_filter_resets (it only turns the heuristic on or off), nor does this.
Method::Accept Method::acceptable(double theta_t, double phi_t, double alpha) {
  if (theta_t > theta_max_) return Accept::no;
  const double theta = theta_cur_, phi = phi_cur_, gd = gd_;
  const bool switching =
      gd < 0 && alpha * std::pow(-gd, o_.s_phi) > o_.delta * std::pow(theta, o_.s_theta);
  const bool armijo = compare_le(phi_t - phi, o_.eta_phi * alpha * gd, phi);
  bool ok = false;
  if (switching && theta <= theta_min_)
    ok = armijo;
  else
    ok = sufficient_decrease(theta_t, phi_t, theta, phi);
  if (!ok) {
    filter_.last_reject = false;
    return Accept::no;
  }
  if (!filter_.accepts(theta_t, phi_t)) {
    filter_.last_reject = true;
    return Accept::no;
  }
  if (o_.max_filter_resets > 0) {
    if (!filter_.last_reject) {
      filter_.rejections = 0;
    } else if (++filter_.rejections >= o_.filter_reset_trigger) {
      reset_filter();
      ++n_filter_resets_;
      if (o_.print_level >= 6)
        say("  filter reset in iteration " + std::to_string(iter_) + " (the last rejection " +
            "due to the filter in " + std::to_string(o_.filter_reset_trigger) +
            " iterations in a row)\n");
    }
  }
  filter_.last_reject = false;
  return switching && armijo ? Accept::f_type : Accept::h_type;
}

bool Method::sufficient_decrease(double theta_t, double phi_t, double theta, double phi) const {
  return compare_le(theta_t, (1 - o_.gamma_theta) * theta, theta) ||
         compare_le(phi_t - phi, -o_.gamma_phi * theta, phi);
}

void Method::reset_filter() {
  filter_.entries.clear();  // (keeping its capacity: no allocation in the iterations)
  filter_.last_reject = false;
  filter_.rejections = 0;
}

// Takes a step whose trial point (xt, st) was evaluated (ft, gt, ct): the multipliers move by
// accept_step, the primal variables become exactly the evaluated point.
void Method::take_trial(const VectorXd& xt, const VectorXd& st, double ft, const VectorXd& gt,
                        const VectorXd& ct, double a_pr, double a_du, const VectorXd& dx,
                        const VectorXd& ds, const VectorXd& yp, const VectorXd& dzl,
                        const VectorXd& dzu, const VectorXd& dvl, const VectorXd& dvu) {
  accept_step(a_pr, a_du, dx, ds, yp, dzl, dzu, dvl, dvu);
  x_ = xt;
  s_slk_ = st;
  f_ = ft;
  g_ = gt;
  c_ = ct;
}

void Method::add_to_filter(double theta, double phi) {
  const double tf = (1 - o_.gamma_theta) * theta, pf = phi - o_.gamma_phi * theta;
  // Entries the new one dominates are dropped.
  std::erase_if(filter_.entries, [&](const auto& e) { return e.first >= tf && e.second >= pf; });
  filter_.entries.emplace_back(tf, pf);
}

void Method::accept_step(double alpha_pr, double alpha_du, const VectorXd& dx, const VectorXd& ds,
                         const VectorXd& yplus, const VectorXd& dzl, const VectorXd& dzu,
                         const VectorXd& dvl, const VectorXd& dvu) {
  x_ += alpha_pr * dx;
  s_slk_ += alpha_pr * ds;
  y_ += alpha_pr * (yplus - y_);
  zl_ += alpha_du * dzl;
  zu_ += alpha_du * dzu;
  vl_ += alpha_du * dvl;
  vu_ += alpha_du * dvu;
  // Keep every bound multiplier within a factor kappa_sigma of mu / gap (Ipopt's eq. 16).
  const double ks = o_.kappa_sigma;
  auto safeguard = [&](double& m, double gap) {
    m = std::max(std::min(m, ks * mu_ / gap), mu_ / (ks * gap));
  };
  for (int j = 0; j < n_; ++j) {
    if (has_l_[z(j)]) safeguard(zl_[j], x_[j] - xl_[j]);
    if (has_u_[z(j)]) safeguard(zu_[j], xu_[j] - x_[j]);
  }
  for (int j = 0; j < ms_; ++j) {
    if (has_sl_[z(j)]) safeguard(vl_[j], s_slk_[j] - sl_[j]);
    if (has_su_[z(j)]) safeguard(vu_[j], su_[j] - s_slk_[j]);
  }
  alpha_pr_ = alpha_pr;
  alpha_du_ = alpha_du;
}

void Method::save_point(SavedPoint& a) const {
  a.x = x_, a.s = s_slk_, a.y = y_, a.zl = zl_, a.zu = zu_, a.vl = vl_, a.vu = vu_;
  a.g = g_, a.c = c_, a.f = f_, a.iter = iter_;
}

void Method::restore_point(const SavedPoint& a) {
  x_ = a.x, s_slk_ = a.s, y_ = a.y, zl_ = a.zl, zu_ = a.zu, vl_ = a.vl, vu_ = a.vu;
  g_ = a.g, c_ = a.c, f_ = a.f;
}

nlp::Result Method::finish_at_acceptable_point(const std::string& why) {
  say(why + ": back to the acceptable point of iteration " +
      std::to_string(acceptable_point_.iter) + ".\n");
  restore_point(acceptable_point_);
  if (!eval_derivatives()) return finish("Invalid_Number_Detected", false, false);
  return finish("Solved_To_Acceptable_Level", true, true);
}

// The barrier problem's primal-dual error at the current iterate and its derivatives: the 1-norms
// of the dual infeasibility, the rows and the complementarity (x_j - l_j) z_j - mu, over their
// number of entries (Ipopt's primal_dual_system_error).
double Method::primal_dual_error(double mu) const {
  VectorXd lam = dg_.cwiseProduct(y_);
  VectorXd jty(n_);
  map_->jacobian_transpose_times(blocks_, cs(lam), ms(jty));
  double sum = 0;
  int count = 0;
  for (int j = 0; j < n_; ++j) {
    if (fixed_[z(j)]) continue;
    sum += std::abs(df_ * grad_[j] + jty[j] - zl_[j] + zu_[j]);
    ++count;
    if (has_l_[z(j)]) sum += std::abs((x_[j] - xl_[j]) * zl_[j] - mu), ++count;
    if (has_u_[z(j)]) sum += std::abs((xu_[j] - x_[j]) * zu_[j] - mu), ++count;
  }
  for (int j = 0; j < ms_; ++j) {
    sum += std::abs(-y_[slack_row_[z(j)]] - vl_[j] + vu_[j]);
    ++count;
    if (has_sl_[z(j)]) sum += std::abs((s_slk_[j] - sl_[j]) * vl_[j] - mu), ++count;
    if (has_su_[z(j)]) sum += std::abs((su_[j] - s_slk_[j]) * vu_[j] - mu), ++count;
  }
  sum += c_.lpNorm<1>();
  count += m_;
  return sum / std::max(1, count);
}

// One step of Ipopt's soft restoration phase along the current direction: the primal and dual
// variables move by the same alpha (both fractions to the boundary). Taken if the original filter
// accepts the point (`original`, the phase ends) or if the primal-dual error falls by
// soft_resto_pderror_reduction_factor; otherwise the iterate is left as it was.
bool Method::soft_restoration_step(bool& original) {
  original = false;
  const double alpha = std::min(fraction_to_boundary(dx_, ds_, tau_),
                                dual_fraction_to_boundary(dzl_, dzu_, dvl_, dvu_, tau_));
  VectorXd &xt = trial_x_, &st = trial_s_, &gt = trial_g_, &ct = trial_c_;
  xt = x_ + alpha * dx_;
  st = s_slk_ + alpha * ds_;
  double ft = 0;
  if (!eval_values(xt, ft, gt)) return false;
  residual(gt, st, ct);
  const double th = theta(ct), ph = barrier(ft, xt, st);
  if (!std::isfinite(th) || !std::isfinite(ph)) return false;
  ls_trials_ = 1;
  if (acceptable(th, ph, 0.0) != Accept::no) {
    original = true;
    take_trial(xt, st, ft, gt, ct, alpha, alpha, dx_, ds_, yplus_, dzl_, dzu_, dvl_, dvu_);
    alpha_char_ = 'S';
    return true;
  }
  const double before = primal_dual_error(mu_);
  SavedPoint& keep = soft_keep_;
  save_point(keep);
  take_trial(xt, st, ft, gt, ct, alpha, alpha, dx_, ds_, yplus_, dzl_, dzu_, dvl_, dvu_);
  if (eval_derivatives() &&
      primal_dual_error(mu_) <= o_.soft_resto_pderror_reduction_factor * before) {
    alpha_char_ = 's';
    derivatives_current_ = true;  // at the new iterate: the next iteration need not evaluate
    return true;
  }
  restore_point(keep);
  eval_derivatives();  // back to the current point's derivatives
  return false;
}

bool Method::line_search() {
  tau_ = std::max(o_.tau_min, 1 - mu_);
  theta_cur_ = theta(c_);
  phi_cur_ = barrier(f_, x_, s_slk_);
  gd_ = qp_grad_.dot(dx_);
  for (int j = 0; j < ms_; ++j) {
    double gp = 0;
    if (has_sl_[z(j)]) gp -= mu_ / (s_slk_[j] - sl_[j]);
    if (has_su_[z(j)]) gp += mu_ / (su_[j] - s_slk_[j]);
    gd_ += gp * ds_[j];
  }
  const double alpha_max = fraction_to_boundary(dx_, ds_, tau_);
  const double alpha_du = dual_fraction_to_boundary(dzl_, dzu_, dvl_, dvu_, tau_);
  if (o_.print_step_limit) print_step_limit(alpha_max);
  // The trial point, in the method's buffers (line_search() hands over to backtrack() only after
  // its own trials).
  VectorXd &xt = trial_x_, &st = trial_s_, &gt = trial_g_, &ct = trial_c_;
  double ft = 0;
  auto take = [&](auto&&... step) { take_trial(xt, st, ft, gt, ct, step...); };
  // A tiny step (round-off level in every variable) is taken whole: the barrier problem is solved
  // as well as it can be, and mu goes down at the next iteration.
  double rel = 0;
  for (int j = 0; j < n_; ++j) rel = std::max(rel, std::abs(dx_[j]) / (1 + std::abs(x_[j])));
  for (int j = 0; j < ms_; ++j) rel = std::max(rel, std::abs(ds_[j]) / (1 + std::abs(s_slk_[j])));
  tiny_step_ = rel < 10 * eps && (yplus_ - y_).lpNorm<Eigen::Infinity>() < 1e-2;
  if (tiny_step_) {
    xt = x_ + alpha_max * dx_;
    st = s_slk_ + alpha_max * ds_;
    if (eval_values(xt, ft, gt)) {
      residual(gt, st, ct);
      take(alpha_max, alpha_du, dx_, ds_, yplus_, dzl_, dzu_, dvl_, dvu_);
      alpha_char_ = 'T';
      ls_trials_ = 1;
      return true;
    }
  }
  // Ipopt's watchdog: after watchdog_shortened_iter_trigger shortened steps in a row, take full
  // steps for up to watchdog_trial_iter_max iterations; if none becomes acceptable against the
  // point where it started, go back there and backtrack (without its first trial).
  bool skip_first = false;
  if (!in_watchdog_ && o_.watchdog_shortened_iter_trigger > 0 &&
      shortened_ >= o_.watchdog_shortened_iter_trigger) {
    in_watchdog_ = true;
    watchdog_trials_ = 0;
    // Into the snapshot's own buffers (same sizes every time: no allocation after the first).
    save_point(wd_.point);
    wd_.dx = dx_, wd_.ds = ds_, wd_.yplus = yplus_;
    wd_.dzl = dzl_, wd_.dzu = dzu_, wd_.dvl = dvl_, wd_.dvu = dvu_;
    wd_.mu = mu_, wd_.tau = tau_, wd_.theta = theta_cur_, wd_.phi = phi_cur_, wd_.gd = gd_;
    wd_.alpha_max = alpha_max, wd_.alpha_du = alpha_du;
    wd_.filter = filter_.entries;
  }
  if (in_watchdog_) {
    // The trial point is judged against the watchdog's reference point.
    const double th_c = theta_cur_, ph_c = phi_cur_, gd_c = gd_;
    theta_cur_ = wd_.theta;
    phi_cur_ = wd_.phi;
    gd_ = wd_.gd;
    xt = x_ + alpha_max * dx_;
    st = s_slk_ + alpha_max * ds_;
    ls_trials_ = 1;
    Accept a = Accept::no;
    const bool ok = eval_values(xt, ft, gt);
    if (ok) {
      residual(gt, st, ct);
      const double th = this->theta(ct), ph = barrier(ft, xt, st);
      if (std::isfinite(ph) && std::isfinite(th)) a = acceptable(th, ph, wd_.alpha_max);
    }
    if (a != Accept::no) {
      in_watchdog_ = false;
      shortened_ = 0;
      if (a == Accept::h_type) add_to_filter(theta_cur_, phi_cur_);
      take(alpha_max, alpha_du, dx_, ds_, yplus_, dzl_, dzu_, dvl_, dvu_);
      alpha_char_ = a == Accept::f_type ? 'f' : 'h';
      return true;
    }
    theta_cur_ = th_c;
    phi_cur_ = ph_c;
    gd_ = gd_c;
    if (ok && ++watchdog_trials_ <= o_.watchdog_trial_iter_max) {
      take(alpha_max, alpha_du, dx_, ds_, yplus_, dzl_, dzu_, dvl_, dvu_);
      alpha_char_ = 'w';
      return true;
    }
    // Back to where the watchdog started, and a regular backtracking search from there.
    in_watchdog_ = false;
    current_acceptable_ = false;  // (not tested at that point in this iteration)
    shortened_ = 0;
    restore_point(wd_.point);
    dx_ = wd_.dx;
    ds_ = wd_.ds;
    yplus_ = wd_.yplus;
    dzl_ = wd_.dzl;
    dzu_ = wd_.dzu;
    dvl_ = wd_.dvl;
    dvu_ = wd_.dvu;
    mu_ = wd_.mu;
    tau_ = wd_.tau;
    theta_cur_ = wd_.theta;
    phi_cur_ = wd_.phi;
    gd_ = wd_.gd;
    filter_.entries = wd_.filter;
    return backtrack(wd_.alpha_max, wd_.alpha_du, true);
  }
  return backtrack(alpha_max, alpha_du, skip_first);
}

bool Method::backtrack(double alpha_max, double alpha_du, bool skip_first) {
  // The trial point, in the method's buffers (line_search() hands over to backtrack() only after
  // its own trials).
  VectorXd &xt = trial_x_, &st = trial_s_, &gt = trial_g_, &ct = trial_c_;
  double ft = 0;
  auto take = [&](auto&&... step) { take_trial(xt, st, ft, gt, ct, step...); };
  // The smallest step before restoration (Ipopt's alpha_min, eq. 23).
  const double theta = theta_cur_;
  double amin = o_.gamma_theta;
  if (gd_ < 0) {
    amin = std::min(amin, o_.gamma_phi * theta / -gd_);
    if (theta <= theta_min_)
      amin = std::min(amin, o_.delta * std::pow(theta, o_.s_theta) / std::pow(-gd_, o_.s_phi));
  }
  amin *= o_.alpha_min_frac;
  double alpha = skip_first ? alpha_max * o_.alpha_red_factor : alpha_max;
  ls_trials_ = skip_first ? 1 : 0;
  for (bool first = !skip_first;; first = false) {
    xt = x_ + alpha * dx_;
    st = s_slk_ + alpha * ds_;
    ++ls_trials_;
    if (eval_values(xt, ft, gt)) {
      residual(gt, st, ct);
      const double th = this->theta(ct), ph = barrier(ft, xt, st);
      if (std::isfinite(ph) && std::isfinite(th)) {
        const Accept a = acceptable(th, ph, alpha);
        if (o_.print_level >= 9) {
          // Ipopt's J_DETAILED line-search trace: the trial's theta and phi against the current.
          char buf[200];
          std::snprintf(buf, sizeof buf,
                        "  trial alpha %.6e: theta %.8e (current %.8e), phi %.10e (current "
                        "%.10e): %s\n",
                        alpha, th, theta_cur_, ph, phi_cur_,
                        a == Accept::no ? "rejected" : "accepted");
          say(buf);
        }
        if (a != Accept::no) {
          if (a == Accept::h_type) add_to_filter(theta_cur_, phi_cur_);
          take(alpha, alpha_du, dx_, ds_, yplus_, dzl_, dzu_, dvl_, dvu_);
          alpha_char_ = a == Accept::f_type ? 'f' : 'h';
          shortened_ = ls_trials_ > 1 ? shortened_ + 1 : 0;
          return true;
        }
        // Second-order corrections at the first trial point.
        if (first && th >= theta_cur_ && o_.max_soc > 0) {
          VectorXd &csoc = soc_.c, &dxs = soc_.dx, &dss = soc_.ds, &yps = soc_.yplus,
                   &dzl = soc_.dzl, &dzu = soc_.dzu, &dvl = soc_.dvl, &dvu = soc_.dvu;
          csoc = alpha * c_ + ct;
          double theta_old = th;
          for (int p = 0; p < o_.max_soc; ++p) {
            solve_direction(csoc, dxs, dss, yps);
            const double asoc = fraction_to_boundary(dxs, dss, tau_);
            xt = x_ + asoc * dxs;
            st = s_slk_ + asoc * dss;
            if (!eval_values(xt, ft, gt)) break;
            residual(gt, st, ct);
            const double ths = this->theta(ct), phs = barrier(ft, xt, st);
            if (!std::isfinite(phs)) break;
            const Accept as = acceptable(ths, phs, alpha);
            if (as != Accept::no) {
              dual_steps(dxs, dss, dzl, dzu, dvl, dvu);
              const double adu = dual_fraction_to_boundary(dzl, dzu, dvl, dvu, tau_);
              if (as == Accept::h_type) add_to_filter(theta_cur_, phi_cur_);
              dx_ = dxs;  // for the log's ||d||
              ds_ = dss;
              take(asoc, adu, dxs, dss, yps, dzl, dzu, dvl, dvu);
              alpha_char_ = as == Accept::f_type ? 'F' : 'H';
              shortened_ = ls_trials_ > 1 ? shortened_ + 1 : 0;
              return true;
            }
            if (ths > o_.kappa_soc * theta_old) break;
            theta_old = ths;
            csoc = asoc * csoc + ct;
          }
        }
      }
    }
    alpha *= o_.alpha_red_factor;
    if (alpha < amin) return false;
  }
}

// ------------------------------------------------------------------------------------------------
// Output

double Method::current_rank_tol() const {
  const auto* ric = dynamic_cast<const stageqp::RiccatiSolver*>(sys_[0].kkt.get());
  return ric ? ric->options().rank_tol : o_.rank_tol;
}

void Method::say(const std::string& text) const {
  if (o_.print_level <= 0) return;
  if (log_)
    log_(text);
  else
    std::fputs(text.c_str(), stdout);
}

void Method::print_header() {
  if (o_.print_level < 5) return;
  char buf[512];
  int nfix = 0;
  for (bool f : fixed_) nfix += f ? 1 : 0;
  std::snprintf(buf, sizeof buf,
                "belay riccati interior point: %d variables (%d fixed), %d rows (%d inequality), "
                "%d stages, KKT solver %s (core/stageqp: %s build)\n\n",
                n_, nfix, m_, ms_, s_.n_stages(), o_.kkt_solver.c_str(), stageqp::build_target());
  say(buf);
  say("iter    objective    inf_pr   inf_du lg(mu)  ||d||  lg(rg) alpha_du alpha_pr  ls\n");
}

// Unscaled violation: equality rows |g - g_lb|, inequality rows beyond their original bounds.
double Method::violation() const {
  double viol = 0;
  for (int i = 0; i < m_; ++i) {
    if (slack_[z(i)] < 0)
      viol = std::max(viol, std::abs(g_[i] - g_lb_[z(i)]));
    else
      viol = std::max({viol, g_lb_[z(i)] - g_[i], g_[i] - g_ub_[z(i)]});
  }
  for (int j = 0; j < n_; ++j) viol = std::max({viol, x_lb_[z(j)] - x_[j], x_[j] - x_ub_[z(j)]});
  return viol;
}

void Method::print_iteration(char mode) {
  if (o_.print_level < 5) return;
  const Errors e = errors(mu_);
  char rg[16];
  if (delta_w_ > 0 && iter_ > 0)
    std::snprintf(rg, sizeof rg, "%5.1f", std::log10(delta_w_));
  else
    std::snprintf(rg, sizeof rg, "    -");
  char buf[256];
  // ||d||: the primal step of x and the slacks, as Ipopt's column.
  const double d = iter_ > 0 ? std::max(dx_.lpNorm<Eigen::Infinity>(),
                                        ds_.size() ? ds_.lpNorm<Eigen::Infinity>() : 0.0)
                             : 0.0;
  std::snprintf(buf, sizeof buf, "%4d%c %14.7e %7.2e %7.2e %5.1f %7.2e %s %7.2e %7.2e%c%3d\n",
                iter_, mode, f_, e.viol_u, e.dual, std::log10(mu_), d, rg, alpha_du_, alpha_pr_,
                iter_ > 0 ? alpha_char_ : ' ', iter_ > 0 ? ls_trials_ : 0);
  say(buf);
}

namespace {
std::string fmt_double(double v, int digits = 3) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// "x[i] of stage k", "u[i] of stage k" or "p[i]" (a global parameter) for NLP variable j.
std::string describe_variable(nlp::StageStructure& s, int j) {
  for (int k = 0; k < s.n_stages(); ++k) {
    const nlp::StageInfo& st = s.stage(k);
    if (st.x.contains(j))
      return "x[" + std::to_string(j - st.x.offset) + "] of stage " + std::to_string(k);
    if (st.u.contains(j))
      return "u[" + std::to_string(j - st.u.offset) + "] of stage " + std::to_string(k);
  }
  const nlp::Range p = s.parameters();
  return "p[" + std::to_string(j - p.offset) + "]";
}

// "row r (family, stage k)" for NLP row r (an inequality: a stage row, never a dynamics row).
std::string describe_row(nlp::StageStructure& s, const std::vector<nlp::Block>& blocks, int r) {
  std::string out = "row " + std::to_string(r) + " (";
  for (const nlp::Block& b : blocks)
    if (r >= b.offset && r < b.offset + b.size) {
      out += b.name + ", ";
      break;
    }
  for (int k = 0; k < s.n_stages(); ++k) {
    const auto& rows = s.stage(k).rows;
    if (std::binary_search(rows.begin(), rows.end(), r))
      return out + "stage " + std::to_string(k) + ")";
  }
  return out + "no stage)";
}
}  // namespace

// The three bounds that cut the step most (print_step_limit): each one's fraction to the boundary,
// what it bounds (x[i] or u[i] of a stage, or a row with its family and stage), its value, the
// bound and the step. Values are the solver's (bounds relaxed, rows scaled).
void Method::print_step_limit(double alpha_max) const {
  if (o_.print_level < 5) return;
  struct Limit {
    double alpha;
    bool row;
    int index;
    double value, bound, step;
  };
  std::vector<Limit> limits;
  for_each_bound_ahead(
      dx_, ds_, tau_,
      [&](double fraction, bool row, int j, double value, double bound, double step) {
        limits.push_back({fraction, row, j, value, bound, step});
      });
  const std::size_t shown = std::min<std::size_t>(3, limits.size());
  std::partial_sort(limits.begin(), limits.begin() + static_cast<std::ptrdiff_t>(shown),
                    limits.end(), [](const Limit& a, const Limit& b) { return a.alpha < b.alpha; });
  const std::vector<nlp::Block> blocks = p_.constraint_blocks();
  std::string line = "step limit: alpha_max " + fmt_double(alpha_max);
  if (shown == 0) line += " (no bound in the step's way)";
  for (std::size_t i = 0; i < shown; ++i) {
    const Limit& l = limits[i];
    line += i ? "; " : ": ";
    line +=
        fmt_double(l.alpha) + " " +
        (l.row ? describe_row(s_, blocks, slack_row_[z(l.index)]) : describe_variable(s_, l.index));
    line += " at " + fmt_double(l.value, 7) + (l.step < 0 ? ", lower " : ", upper ") +
            fmt_double(l.bound, 7) + ", step " + fmt_double(l.step);
  }
  say(line + "\n");
}

bool Method::time_up() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() >
         o_.max_cpu_time;
}

nlp::Result Method::finish(const std::string& status, bool success, bool acceptable) {
  nlp::Result r;
  nlp::Stats& st = r.stats;
  st.status = status;
  st.success = success;
  st.acceptable = acceptable;
  st.iterations = iter_;
  nlp::Point& pt = r.solution;
  pt.x.assign(x_.data(), x_.data() + n_);
  pt.lam_g.resize(z(m_));
  pt.lam_x.resize(z(n_));
  for (int i = 0; i < m_; ++i) pt.lam_g[z(i)] = dg_[i] * y_[i] / df_;
  for (int j = 0; j < n_; ++j) pt.lam_x[z(j)] = (zu_[j] - zl_[j]) / df_;
  // Fixed variables: their multiplier from stationarity, lam_x = -(grad f + J' lam_g).
  if (grad_.size() == n_) {
    VectorXd lam(m_), jty(n_);
    for (int i = 0; i < m_; ++i) lam[i] = pt.lam_g[z(i)];
    map_->jacobian_transpose_times(blocks_, cs(lam), ms(jty));
    for (int j = 0; j < n_; ++j)
      if (fixed_[z(j)]) pt.lam_x[z(j)] = -(grad_[j] + jty[j]);
  }
  double f = 0;
  std::vector<double> g(z(m_));
  const nlp::Bounds b = nlp::Bounds::of(p_);
  st.objective = p_.eval_f(pt.x, f) ? f : f_;
  st.constraint_violation = p_.eval_g(pt.x, g) ? nlp::violation(b, pt.x, g).max() : inf;
  if (grad_.size() == n_ && c_.size() == m_) st.dual_infeasibility = errors(0).dual_u;
  p_.write_to(st);
  st.eval_time += stage_eval_time_;
  st.n_eval_jac_g += n_stage_jac_;
  st.n_eval_hessian += n_stage_hess_;
  st.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (o_.print_level >= 5) {
    // What the linear algebra had to do besides plain factorizations.
    std::string notes;
    if (n_delta_c_ > 0)
      notes += "Rank-deficient stage rows regularized (delta_c) in " + std::to_string(n_delta_c_) +
               " factorizations; the first at " + regularization_notes_ + "\n";
    if (n_rank_refinements_ > 0)
      notes += "rank_tol lowered " + std::to_string(n_rank_refinements_) +
               " times after a KKT residual (now " +
               std::to_string(sys_[0].kkt ? current_rank_tol() : o_.rank_tol) + ")\n";
    if (!resto_failure_.empty()) notes += "The " + resto_failure_ + "\n";
    if (n_filter_resets_ > 0)
      notes +=
          "Filter resets (the last rejection due to the filter in filter_reset_trigger "
          "iterations in a row): " +
          std::to_string(n_filter_resets_) + "\n";
    if (n_resto_resets_ > 0)
      notes += "Restoration line searches that failed and reset p and n (second level, 'R'): " +
               std::to_string(n_resto_resets_) + "\n";
    if (n_emergency_ > 0)
      notes += "Directions that could not be computed (restoration instead): " +
               std::to_string(n_emergency_) + "\n";
    if (n_inaccurate_solves_ > 0) {
      char line[160];
      std::snprintf(line, sizeof line,
                    "KKT solves with a relative residual above 1e-8 after refinement: %d of %d "
                    "(worst %.1e)\n",
                    n_inaccurate_solves_, n_solves_, worst_residual_);
      notes += line;
    }
    if (n_gmres_solves_ > 0)
      notes += "Refinement by GMRES: " + std::to_string(n_gmres_solves_) +
               " solves with the factorizations\n";
    if (n_refine_skipped_ > 0) {
      notes +=
          "Solves not refined (beyond min_refinement_steps), since refinement was rejected "
          "with the same factorization: " +
          std::to_string(n_refine_skipped_) + "\n";
    }
    {
      char line[200];
      std::snprintf(line, sizeof line,
                    "Newton systems: %d factorizations in %.3f s, %d solves with their refinement "
                    "in %.3f s (%.2f ms per iteration together)\n",
                    n_factorizations_, kkt_factor_time_, n_refined_solves_, kkt_solve_time_,
                    iter_ > 0 ? 1e3 * (kkt_factor_time_ + kkt_solve_time_) / iter_ : 0.0);
      notes += line;
    }
    if (o_.weak_row_tol > 0)
      notes += "Weak state rows kept as a border (weak_row_tol): up to " +
               std::to_string(max_weak_rows_) + " in a factorization\n";
    if (o_.equality_rows != Settings::Rows::hard) {
      char line[160];
      std::snprintf(line, sizeof line,
                    "Newton systems with the equality rows augmented: %d (the others: hard rows, "
                    "where the penalized system was not positive definite)\n",
                    n_augmented_);
      notes += line;
    }
    char buf[1024];
    std::snprintf(buf, sizeof buf,
                  "\nNumber of iterations: %d\nObjective: %.16e\nConstraint violation: %.2e\n"
                  "Dual infeasibility: %.2e\n%sEXIT: %s\n",
                  iter_, st.objective, st.constraint_violation, st.dual_infeasibility,
                  notes.c_str(), status.c_str());
    say(buf);
  }
  return r;
}

// ------------------------------------------------------------------------------------------------
// Initial multipliers: the least-squares estimate of the equality multipliers (Ipopt's
// constr_mult_init_max), from a stage QP with H = I; y_ is kept if the estimate exceeds max_norm.

void Method::least_squares_multipliers(double max_norm) {
  if (max_norm <= 0 || m_ == 0) return;
  const double saved_w = delta_w_;
  delta_w_ = 1;  // diag = 1: H = I
  select_qp(Shape::hard);
  build_condensed(false);
  // Slacks: weight 1 (their identity block), no barrier terms.
  for (int j = 0; j < ms_; ++j) {
    sigma_s_[j] = 1;
    row_weight_[slack_row_[z(j)]] = 1;
  }
  // Zero Hessian blocks: H = I plus the condensed slack rows.
  std::vector<nlp::StageBlocks> saved = blocks_;
  for (auto& b : blocks_) b.hessian.setZero();
  map_->assemble_matrices(blocks_, {cs(diag_), cs(row_weight_), cs(dg_)}, Shape::hard, *qp_);
  const stageqp::FactorInfo info = factor_system();
  blocks_ = std::move(saved);
  delta_w_ = saved_w;
  if (info.inertia != stageqp::Inertia::correct) return;
  // Linear terms: grad f - z_L + z_U for x; v_U - v_L for the slacks (through row_shift).
  for (int j = 0; j < n_; ++j) qp_grad_[j] = df_ * grad_[j] - zl_[j] + zu_[j];
  row_shift_ = VectorXd::Zero(m_);
  for (int j = 0; j < ms_; ++j) row_shift_[slack_row_[z(j)]] = vu_[j] - vl_[j];
  VectorXd zero = VectorXd::Zero(m_);
  map_->assemble_vectors(blocks_, cs(qp_grad_), cs(row_shift_), cs(dg_), cs(zero), Shape::hard,
                         *qp_);
  kkt_->solve(*qp_, *sol_);
  VectorXd w(n_), y = VectorXd::Zero(m_);
  fixed_mult_.assign(z(n_), 0.0);
  map_->extract(*sol_, cs(dg_), Shape::hard, ms(w), ms(y), fixed_mult_);
  VectorXd jw(m_);
  map_->jacobian_times(blocks_, cs(w), ms(jw));
  for (int j = 0; j < ms_; ++j) {
    const int i = slack_row_[z(j)];
    y[i] = dg_[i] * jw[i] + row_shift_[i];
  }
  if (y.allFinite() && y.lpNorm<Eigen::Infinity>() <= max_norm) y_ = y;
}

// ------------------------------------------------------------------------------------------------

// The vectors an iteration reuses, sized once (an iteration allocates nothing; the Newton system
// of a shape is made the first time the method needs it, in select_qp()).
void Method::size_buffers() {
  for (VectorXd* v : {&trial_x_, &jty_, &soc_.dx, &soc_.dzl, &soc_.dzu}) v->resize(n_);
  for (VectorXd* v : {&trial_g_, &trial_c_, &lam_, &jdx_, &soc_.c, &soc_.yplus}) v->resize(m_);
  for (VectorXd* v : {&trial_s_, &gphis_, &soc_.ds, &soc_.dvl, &soc_.dvu}) v->resize(ms_);
  for (SavedPoint* p : {&acceptable_point_, &soft_keep_, &wd_.point}) {
    for (VectorXd* v : {&p->x, &p->zl, &p->zu}) v->resize(n_);
    for (VectorXd* v : {&p->y, &p->g, &p->c}) v->resize(m_);
    for (VectorXd* v : {&p->s, &p->vl, &p->vu}) v->resize(ms_);
  }
  for (VectorXd* v : {&wd_.dx, &wd_.dzl, &wd_.dzu}) v->resize(n_);
  wd_.yplus.resize(m_);
  for (VectorXd* v : {&wd_.ds, &wd_.dvl, &wd_.dvu}) v->resize(ms_);
  filter_.entries.reserve(256);
  wd_.filter.reserve(256);
}

nlp::Result Method::run(const nlp::Point* warm) {
  classify();
  size_buffers();
  VectorXd start;
  init_point(warm, start);
  if (!eval_values(x_, f_, g_))
    throw std::runtime_error("the objective or the rows cannot be evaluated at the starting point");
  compute_scaling(start);
  init_slacks_and_multipliers(warm);
  residual(g_, s_slk_, c_);
  select_qp(Shape::hard);
  if (!eval_derivatives()) return finish("Invalid_Number_Detected", false, false);
  if (!(warm && o_.warm_start_init_point && !warm->lam_g.empty())) {
    least_squares_multipliers(o_.constr_mult_init_max);
    if (!eval_derivatives()) return finish("Invalid_Number_Detected", false, false);
  }
  const double theta0 = theta(c_);
  theta_max_ = o_.theta_max_fact * std::max(1.0, theta0);
  theta_min_ = o_.theta_min_fact * std::max(1.0, theta0);
  mu_ = o_.mu_init;
  tau_ = std::max(o_.tau_min, 1 - mu_);
  print_header();
  for (iter_ = 0;; ++iter_) {
    if (iter_ > 0 && !std::exchange(derivatives_current_, false) && !eval_derivatives())
      return finish("Invalid_Number_Detected", false, false);
    Errors e = errors(mu_);
    print_iteration(' ');
    if (cb_ && !cb_(iter_, f_, e.viol_u, e.dual))
      return finish("User_Requested_Stop", false, false);
    const double e0 = e.e(e.compl0);
    if (e0 <= o_.tol && e.dual_u <= o_.dual_inf_tol && e.viol_u <= o_.constr_viol_tol &&
        e.compl_u <= o_.compl_inf_tol)
      return finish("Solve_Succeeded", true, false);
    current_acceptable_ = e0 <= o_.acceptable_tol && e.dual_u <= o_.acceptable_dual_inf_tol &&
                          e.viol_u <= o_.acceptable_constr_viol_tol &&
                          e.compl_u <= o_.acceptable_compl_inf_tol;
    if (current_acceptable_) {
      if (o_.acceptable_iter > 0 && ++acceptable_count_ >= o_.acceptable_iter)
        return finish("Solved_To_Acceptable_Level", true, true);
      // Ipopt's backup: the last acceptable iterate, for a restoration phase called later at an
      // almost feasible point.
      save_point(acceptable_point_);
    } else {
      acceptable_count_ = 0;
    }
    if (iter_ >= o_.max_iter) return finish("Maximum_Iterations_Exceeded", false, false);
    if (time_up()) return finish("Maximum_CpuTime_Exceeded", false, false);
    // Monotone barrier update (Fiacco-McCormick), possibly several times.
    const double mu_floor = std::max(o_.mu_min, 0.0);
    while ((e.e(e.compl_mu) <= o_.barrier_tol_factor * mu_ || tiny_step_) && mu_ > mu_floor) {
      const double next =
          std::max(mu_floor, std::min(o_.mu_linear_decrease_factor * mu_,
                                      std::pow(mu_, o_.mu_superlinear_decrease_power)));
      tiny_step_ = false;
      if (next >= mu_) break;
      mu_ = next;
      tau_ = std::max(o_.tau_min, 1 - mu_);
      reset_filter();
      e = errors(mu_);
    }
    // Ipopt's start_with_resto: the first iteration is a restoration phase (for tests, and for
    // a start far from feasible).
    // A direction that cannot be computed (delta_w beyond its maximum, a non-finite step) sends
    // the method to the restoration phase, as Ipopt's emergency mode does.
    bool resto_now = iter_ == 0 && o_.start_with_resto;
    if (!resto_now && !direction()) {
      if (m_ == 0) return finish("Error_In_Step_Computation", false, false);
      say("WARNING: Problem in step computation; switching to emergency mode.\n");
      ++n_emergency_;
      resto_now = true;
    }
    if (resto_now) {
      theta_cur_ = theta(c_);
      phi_cur_ = barrier(f_, x_, s_slk_);
    }
    bool accepted = false;
    if (!resto_now) {
      if (in_soft_resto_) {
        // Ipopt's soft restoration phase, continued: at most max_soft_resto_iters steps.
        tau_ = std::max(o_.tau_min, 1 - mu_);
        tiny_step_ = false;
        theta_cur_ = theta(c_);
        phi_cur_ = barrier(f_, x_, s_slk_);
        bool original = false;
        accepted =
            ++soft_resto_count_ <= o_.max_soft_resto_iters && soft_restoration_step(original);
        if (accepted && original) in_soft_resto_ = false, soft_resto_count_ = 0;
      } else {
        accepted = line_search();
        if (!accepted && o_.soft_resto_pderror_reduction_factor > 0) {
          // Before a restoration phase, Ipopt tries the same direction with one step length for
          // primal and dual variables, kept if it lowers the barrier problem's primal-dual error
          // (its soft restoration phase, BacktrackingLineSearch). The failing point enters the
          // filter first, as for a restoration phase.
          add_to_filter(theta_cur_, phi_cur_);
          bool original = false;
          accepted = soft_restoration_step(original);
          if (accepted && !original) in_soft_resto_ = true, soft_resto_count_ = 0;
        }
      }
    }
    if (!accepted) {
      in_soft_resto_ = false;
      soft_resto_count_ = 0;
      // Ipopt's rules before a restoration phase (BacktrackingLineSearch): at an acceptable point
      // the solve ends there; at an almost feasible one (scaled violation <= tol / 100) a
      // restoration phase cannot make progress, and the solve ends at the last acceptable
      // iterate if there was one. Without them a nearly optimal point whose last steps stall
      // (the climb: dual infeasibility 1e-7 against tol 1e-8) spends the rest of max_iter in
      // restoration.
      if (!(iter_ == 0 && o_.start_with_resto)) {
        if (current_acceptable_) {
          say("Restoration phase called at an acceptable point: the solve ends there.\n");
          return finish("Solved_To_Acceptable_Level", true, true);
        }
        const double violation = c_.lpNorm<Eigen::Infinity>();  // scaled, as errors()
        if (violation <= 1e-2 * o_.tol) {
          if (acceptable_point_.iter < 0) {
            say("Restoration phase called at an almost feasible point (violation " +
                std::to_string(violation) + "), and no acceptable point to go back to.\n");
            return finish("Restoration_Failed", false, false);
          }
          return finish_at_acceptable_point("Restoration phase called at an almost feasible point");
        }
      }
      switch (restoration()) {
        case Resto::done:
          break;
        case Resto::infeasible:
          return finish("Infeasible_Problem_Detected", false, false);
        case Resto::failed:
          if (acceptable_point_.iter >= 0)  // Ipopt: back to the last acceptable iterate
            return finish_at_acceptable_point("Restoration phase failed");
          return finish("Restoration_Failed", false, false);
        case Resto::stopped:
          return finish("User_Requested_Stop", false, false);
        case Resto::max_iter:
          return finish("Maximum_Iterations_Exceeded", false, false);
      }
    }
  }
}

}  // namespace detail

InteriorPoint::InteriorPoint() : options_(option_table().defaults()) {}

InteriorPoint::InteriorPoint(const nlp::OptionMap& options) : InteriorPoint() {
  for (const auto& [name, value] : options) set_option(name, value);
}

void InteriorPoint::set_option(const std::string& name, const nlp::OptionValue& value) {
  options_[name] = option_table().convert(name, value);
}

nlp::Result InteriorPoint::solve(nlp::Problem& problem, const nlp::Point* warm_start,
                                 const nlp::IterationCallback& on_iteration) {
  nlp::check_structure(problem);
  nlp::StageStructure* s = problem.stage_structure();
  if (s == nullptr)
    throw std::invalid_argument("the riccati solver needs a problem with a stage structure: " +
                                problem.stage_structure_error());
  if (!problem.has_hessian())
    throw std::invalid_argument(
        "the riccati solver needs the exact Hessian, and this problem has none (a numeric "
        "integrator with first-order sensitivities: use rk4, or the ipopt solver)");
  if (warm_start) {
    const auto n = static_cast<std::size_t>(problem.n_var());
    const auto m = static_cast<std::size_t>(problem.n_con());
    if (warm_start->x.size() != n ||
        (!warm_start->lam_g.empty() && warm_start->lam_g.size() != m) ||
        (!warm_start->lam_x.empty() && warm_start->lam_x.size() != n))
      throw std::invalid_argument(
          "riccati: the warm start's sizes (x " + std::to_string(warm_start->x.size()) +
          ", lam_g " + std::to_string(warm_start->lam_g.size()) + ", lam_x " +
          std::to_string(warm_start->lam_x.size()) + ") do not match the problem (" +
          std::to_string(n) + " variables, " + std::to_string(m) + " rows)");
  }
  const detail::Settings settings = detail::read_settings(options_);
  nlp::TimedProblem timed(problem);
  detail::Method method(settings, timed, *s, log_sink_, on_iteration);
  return method.run(warm_start);
}

}  // namespace belay::riccati
