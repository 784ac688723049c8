// The feasibility restoration phase (Wächter & Biegler 2006, §3.3), on the same stages.
//
// When the filter line search finds no acceptable step, the method minimizes the infeasibility
// from the current point x_R:
//
//   minimize   rho sum_i (p_i + n_i) + zeta/2 |D_R (x - x_R)|^2
//   subject to c_i(x, s) - p_i + n_i = 0     every row (dynamics, equality, inequality with slack)
//              p, n >= 0 and the bounds of x and s
//
// with zeta = sqrt(mu) and D_R = diag(min(1, 1/|x_R|)), by the same barrier method with its own
// filter. p and n enter one row each, so they are eliminated from every Newton system in closed
// form: p_i - n_i moves by delta_i y_i plus a constant, delta_i = 1/Sigma_p + 1/Sigma_n
// (+ 1/D_s for an inequality row's slack). A relaxed stage row is then a condensed row with weight
// 1 / delta_i; a relaxed dynamics row keeps the QP's dynamics explicit with an extra control
// r_i = -(p_i - n_i) of Hessian 1 / delta_i (StageMap's `relaxed` shape), so the restoration's
// Newton systems are stage QPs too. Option resto_relax_dynamics = no keeps the dynamics exact
// (they can always be met, they define x_{k+1}), which is cheaper but restores feasibility along
// the dynamics' manifold only: from a point far from it the phase can fail where Ipopt's succeeds.
//
// The phase ends when the original problem's point is acceptable to the original filter and its
// infeasibility fell by required_infeasibility_reduction; it reports local infeasibility when the
// restoration problem converges at a point that is still infeasible.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "method.hpp"

namespace belay::riccati::detail {

namespace {

// Ipopt's closed form of p and n for a row residual c at barrier mu and penalty rho (eq. 33):
// the minimizer of rho (p + n) - mu ln p - mu ln n subject to c - p + n = 0.
void initial_pn(double c, double mu, double rho, double& p, double& n) {
  const double a = (mu - rho * c) / (2 * rho);
  n = a + std::sqrt(a * a + mu * c / (2 * rho));
  p = c + n;
}

}  // namespace

// The original problem's bound multipliers after a restoration phase, as Ipopt sets them: one
// Newton step for complementarity at the original mu from the multipliers before the phase,
// taking the phase's whole move of x and s as the primal step (with the fraction to the
// boundary); if then any exceeds bound_mult_reset_threshold, all start over at 1.
void Method::bound_multipliers_after(const VectorXd& x0, const VectorXd& s0, const VectorXd& zl0,
                                     const VectorXd& zu0, const VectorXd& vl0, const VectorXd& vu0,
                                     double mu0) {
  zl_ = zl0;
  zu_ = zu0;
  vl_ = vl0;
  vu_ = vu0;
  VectorXd dzl, dzu, dvl, dvu;
  dual_steps_at(x0, s0, mu0, x_ - x0, s_slk_ - s0, dzl, dzu, dvl, dvu);
  const double a = dual_fraction_to_boundary(dzl, dzu, dvl, dvu, std::max(o_.tau_min, 1 - mu0));
  zl_ += a * dzl;
  zu_ += a * dzu;
  vl_ += a * dvl;
  vu_ += a * dvu;
  const double largest = std::max({zl_.size() ? zl_.lpNorm<Eigen::Infinity>() : 0.0,
                                   zu_.size() ? zu_.lpNorm<Eigen::Infinity>() : 0.0,
                                   vl_.size() ? vl_.lpNorm<Eigen::Infinity>() : 0.0,
                                   vu_.size() ? vu_.lpNorm<Eigen::Infinity>() : 0.0});
  if (largest > o_.bound_mult_reset_threshold) {
    for (int j = 0; j < n_; ++j) {
      if (has_l_[z(j)]) zl_[j] = 1;
      if (has_u_[z(j)]) zu_[j] = 1;
    }
    for (int j = 0; j < ms_; ++j) {
      if (has_sl_[z(j)]) vl_[j] = 1;
      if (has_su_[z(j)]) vu_[j] = 1;
    }
  }
}

Method::Resto Method::restoration() {
  const double rho = o_.resto_penalty_parameter;
  resto_reset_last_ = false;
  shortened_ = 0;
  in_watchdog_ = false;
  const double theta_ref = theta(c_);
  // Ipopt's reference for leaving the phase: the primal infeasibility (max norm) and the barrier
  // objective of the point where it started.
  const double inf_pr_ref = c_.size() ? c_.lpNorm<Eigen::Infinity>() : 0.0;
  const double phi_ref = phi_cur_;
  // Ipopt puts the point that failed into the filter, so that the phase must leave it behind.
  add_to_filter(theta_cur_, phi_cur_);
  const VectorXd x_ref = x_, s_ref = s_slk_;
  const VectorXd zl0 = zl_, zu0 = zu_, vl0 = vl_, vu0 = vu_;  // the original problem's
  // D_R^2 in the term itself; in its gradient and Hessian D_R^2 or, as Ipopt 3.11, D_R
  // (resto_proximity_form).
  VectorXd dr2 = VectorXd::Zero(n_), drd = VectorXd::Zero(n_);
  for (int j = 0; j < n_; ++j)
    if (!fixed_[z(j)]) {
      const double d = std::min(1.0, 1.0 / std::abs(x_ref[j]));
      dr2[j] = d * d;
      drd[j] = o_.resto_proximity_exact ? d * d : d;
    }
  // The relaxed rows.
  std::vector<int> rows;
  std::vector<int> pos(z(m_), -1);
  const bool relax_dyn = o_.resto_relax_dynamics;
  for (int i = 0; i < m_; ++i)
    if (relax_dyn || kind_[z(i)] != RowKind::dynamics) {
      pos[z(i)] = static_cast<int>(rows.size());
      rows.push_back(i);
    }
  const int nr = static_cast<int>(rows.size());
  double mu = std::max(mu_, c_.lpNorm<Eigen::Infinity>());
  // The proximity term's weight follows the phase's own barrier parameter, as Ipopt's
  // (RestoIpoptNLP::Eta(mu) = resto_proximity_weight sqrt(mu), mu the current one); with the
  // original problem's mu instead the phase's first step on the short jump was another.
  auto zeta = [&mu] { return std::sqrt(mu); };
  VectorXd pp(nr), nn(nr), zp(nr), zn(nr);
  for (int r = 0; r < nr; ++r) {
    initial_pn(c_[rows[z(r)]], mu, rho, pp[r], nn[r]);
    zp[r] = mu / pp[r];
    zn[r] = mu / nn[r];
  }
  VectorXd yr = VectorXd::Zero(m_);
  zl_ = zl_.cwiseMin(rho);
  zu_ = zu_.cwiseMin(rho);
  vl_ = vl_.cwiseMin(rho);
  vu_ = vu_.cwiseMin(rho);

  // The restoration problem's infeasibility and barrier objective.
  auto theta_r = [&](const VectorXd& c, const VectorXd& p, const VectorXd& n) {
    double t = 0;
    for (int i = 0; i < m_; ++i) {
      const int r = pos[z(i)];
      t += std::abs(r < 0 ? c[i] : c[i] - p[r] + n[r]);
    }
    return t;
  };
  auto phi_r = [&](const VectorXd& x, const VectorXd& s, const VectorXd& p, const VectorXd& n) {
    double v = bound_barrier(rho * (p.sum() + n.sum()) +
                                 0.5 * zeta() * (dr2.array() * (x - x_ref).array().square()).sum(),
                             x, s, mu);
    v -= mu * (p.array().log().sum() + n.array().log().sum());
    return v;
  };

  // The original filter and thresholds are set aside; the phase has its own (and its own count
  // for the filter reset heuristic, as Ipopt's restoration phase has its own acceptor).
  Filter original_filter;
  std::swap(original_filter, filter_);
  const double orig_theta_max = theta_max_, orig_theta_min = theta_min_;
  const double orig_mu = mu_;
  // The phase has its own delta_w history, starting empty, and the original problem's is kept
  // for after it: Ipopt's restoration algorithm has its own perturbation handler, initialized
  // at every phase. (Clearing the original's at the phase's end instead made the short jump's
  // first correction after its restoration start at 1e-4 where Ipopt's started at a third of
  // its last value, 2.8, and the two paths parted there.)
  const double orig_delta_w_last = std::exchange(delta_w_last_, 0.0);
  auto leave = [&](Resto r) {
    std::swap(original_filter, filter_);
    theta_max_ = orig_theta_max;
    theta_min_ = orig_theta_min;
    mu_ = orig_mu;
    delta_w_last_ = orig_delta_w_last;
    return r;
  };
  // A failed phase says why (the summary prints it).
  auto fail = [&](const std::string& why) {
    resto_failure_ = "restoration phase failed at iteration " + std::to_string(iter_) + ": " + why;
    return leave(Resto::failed);
  };
  {
    const double t0 = theta_r(c_, pp, nn);
    theta_max_ = o_.theta_max_fact * std::max(1.0, t0);
    theta_min_ = o_.theta_min_fact * std::max(1.0, t0);
  }
  const Shape shape = relax_dyn ? Shape::relaxed : Shape::soft;
  select_qp(shape);
  VectorXd rhs(m_);
  VectorXd dx, ds, yplus, dp(nr), dn(nr), dzl, dzu, dvl, dvu, dzp(nr), dzn(nr), jdx(m_), gphis(ms_);
  VectorXd xt, st, gt, ct, pt(nr), nt(nr);
  for (int rit = 0;; ++rit) {
    if (rit > o_.max_resto_iter) return fail("max_resto_iter reached");
    if (iter_ >= o_.max_iter) return leave(Resto::max_iter);
    // Back to the original problem?
    if (rit > 0) {
      const double th = theta(c_);
      mu_ = orig_mu;
      const double ph = barrier(f_, x_, s_slk_);
      mu_ = mu;
      // As Ipopt's RestoConvergenceCheck: the max-norm infeasibility reduced by the factor (or
      // within the tolerances), then acceptable to the original filter and to the point where
      // the phase started (sufficient decrease of theta or of the barrier objective).
      const double kappa = o_.required_infeasibility_reduction;
      const double inf_pr = c_.size() ? c_.lpNorm<Eigen::Infinity>() : 0.0;
      const double inf_pr_max =
          kappa == 0 ? 0.0 : std::max(kappa * inf_pr_ref, std::min(o_.tol, o_.constr_viol_tol));
      if (inf_pr <= inf_pr_max && original_filter.accepts(th, ph) &&
          sufficient_decrease(th, ph, theta_ref, phi_ref)) {
        bound_multipliers_after(x_ref, s_ref, zl0, zu0, vl0, vu0, orig_mu);
        // Ipopt's constr_mult_reset_threshold: the row multipliers start over from a
        // least-squares estimate if it is at most the threshold, else (and by default) from 0;
        // the restoration problem's own multipliers belong to another Lagrangian.
        y_.setZero();
        if (o_.constr_mult_reset_threshold > 0) {
          if (!eval_derivatives()) return fail("the derivatives cannot be evaluated");
          least_squares_multipliers(o_.constr_mult_reset_threshold);
        }
        return leave(Resto::done);
      }
    }
    // Derivatives at x (the restoration Lagrangian has no objective term: sigma = 0).
    grad_.resize(n_);
    if (!p_.eval_grad_f(cs(x_), ms(grad_))) return fail("the gradient cannot be evaluated");
    {
      VectorXd lam = dg_.cwiseProduct(yr);
      if (!s_.eval_jacobians(cs(x_), blocks_) || !s_.eval_hessians(cs(x_), 0.0, cs(lam), blocks_))
        return fail("the stage derivatives cannot be evaluated");
      ++n_stage_jac_;
      ++n_stage_hess_;
    }
    // Optimality of the restoration problem.
    VectorXd lam = dg_.cwiseProduct(yr), jty(n_);
    map_->jacobian_transpose_times(blocks_, cs(lam), ms(jty));
    double dual = 0, compl0 = 0;
    for (int j = 0; j < n_; ++j)
      if (!fixed_[z(j)])
        dual = std::max(dual,
                        std::abs(zeta() * drd[j] * (x_[j] - x_ref[j]) + jty[j] - zl_[j] + zu_[j]));
    for (int j = 0; j < ms_; ++j)
      dual = std::max(dual, std::abs(-yr[slack_row_[z(j)]] - vl_[j] + vu_[j]));
    for (int r = 0; r < nr; ++r) {
      const double yi = yr[rows[z(r)]];
      dual = std::max({dual, std::abs(rho - yi - zp[r]), std::abs(rho + yi - zn[r])});
    }
    // Complementarity at a barrier parameter m over every pair (p and n with theirs, the bounds
    // of x and s), and Ipopt's scaling of the error (s_d, s_c of eq. 5) over the restoration
    // problem's multipliers, as Ipopt's calculated quantities of the restoration NLP are.
    auto complementarity = [&](double m, double& c_mu, double& c_0, double& sum_z, int& n_z) {
      sum_z = zp.lpNorm<1>() + zn.lpNorm<1>();
      n_z = 2 * nr;
      bound_complementarity(m, c_mu, c_0, sum_z, n_z);
      for (int r = 0; r < nr; ++r) {
        c_mu = std::max({c_mu, std::abs(pp[r] * zp[r] - m), std::abs(nn[r] * zn[r] - m)});
        c_0 = std::max({c_0, std::abs(pp[r] * zp[r]), std::abs(nn[r] * zn[r])});
      }
    };
    double compl_mu = 0, sum_z = 0;
    int n_z = 0;
    complementarity(mu, compl_mu, compl0, sum_z, n_z);
    double sd = 1, sc = 1;
    error_scales(yr.lpNorm<1>(), sum_z, m_, n_z, sd, sc);
    VectorXd cr = c_;
    for (int r = 0; r < nr; ++r) cr[rows[z(r)]] -= pp[r] - nn[r];
    const double primal = cr.lpNorm<Eigen::Infinity>();
    const double e0 = std::max({dual / sd, primal, compl0 / sc});
    if (o_.print_level >= 5) {
      char rg[16];  // the delta_w of the step that led here, as the main log's column
      if (rit > 0 && delta_w_ > 0)
        std::snprintf(rg, sizeof rg, "%5.1f", std::log10(delta_w_));
      else
        std::snprintf(rg, sizeof rg, "    -");
      char buf[256];
      std::snprintf(buf, sizeof buf, "%4dr %14.7e %7.2e %7.2e %5.1f %7.2e %s %7.2e %7.2e%c%3d\n",
                    iter_, f_, violation(), dual, std::log10(mu),
                    rit > 0 ? dx.lpNorm<Eigen::Infinity>() : 0.0, rg, alpha_du_, alpha_pr_,
                    rit > 0 ? alpha_char_ : ' ', rit > 0 ? ls_trials_ : 0);
      say(buf);
    }
    if (cb_ && !cb_(iter_, f_, violation(), dual)) return leave(Resto::stopped);
    // Converged to a minimizer of the infeasibility that is not feasible: locally infeasible.
    if (e0 <= std::max(o_.tol, 1e-8) && theta(c_) > o_.constr_viol_tol)
      return leave(Resto::infeasible);
    // Monotone barrier update of the phase.
    while (std::max({dual / sd, primal, compl_mu / sc}) <= o_.barrier_tol_factor * mu &&
           mu > o_.mu_min) {
      const double next =
          std::max(o_.mu_min, std::min(o_.mu_linear_decrease_factor * mu,
                                       std::pow(mu, o_.mu_superlinear_decrease_power)));
      if (next >= mu) break;
      mu = next;
      reset_filter();
      double c0 = 0, sz = 0;
      int nz = 0;
      complementarity(mu, compl_mu, c0, sz, nz);
    }
    mu_ = mu;
    // The Newton system, with inertia correction on delta_w.
    const double tau = std::max(o_.tau_min, 1 - mu);
    VectorXd sp(nr), sn(nr), a(nr), b(nr), dsr(nr);
    for (int j = 0; j < ms_; ++j) {
      double gp = 0;
      if (has_sl_[z(j)]) gp -= mu / (s_slk_[j] - sl_[j]);
      if (has_su_[z(j)]) gp += mu / (su_[j] - s_slk_[j]);
      gphis[j] = gp;
    }
    auto build = [&]() {
      build_condensed(true);  // diag = Sigma_x + delta_w, sigma_s_ = Sigma_s + delta_w
      for (int j = 0; j < n_; ++j) {
        diag_[j] += zeta() * drd[j];
        double g = zeta() * drd[j] * (x_[j] - x_ref[j]);
        if (has_l_[z(j)]) g -= mu / (x_[j] - xl_[j]);
        if (has_u_[z(j)]) g += mu / (xu_[j] - x_[j]);
        qp_grad_[j] = g;
      }
      row_weight_.setZero();
      row_shift_ = VectorXd::Zero(m_);
      for (int r = 0; r < nr; ++r) {
        const int i = rows[z(r)];
        sp[r] = zp[r] / pp[r] + delta_w_;
        sn[r] = zn[r] / nn[r] + delta_w_;
        a[r] = (mu / pp[r] - rho) / sp[r];
        b[r] = (mu / nn[r] - rho) / sn[r];
        double delta = 1 / sp[r] + 1 / sn[r];
        double shift = cr[i] - a[r] + b[r];
        if (const int j = slack_[z(i)]; j >= 0) {
          delta += 1 / sigma_s_[j];
          shift += gphis[j] / sigma_s_[j];
        }
        dsr[r] = delta;
        row_weight_[i] = 1 / delta;
        row_shift_[i] = shift / delta;
        rhs[i] = shift;  // a relaxed dynamics row's constant term
      }
      map_->assemble_matrices(blocks_, {cs(diag_), cs(row_weight_), cs(dg_)}, shape, *qp_);
      return factor_system();
    };
    delta_w_ = 0;
    stageqp::FactorInfo info = build();
    if (info.inertia != stageqp::Inertia::correct) {
      delta_w_ = delta_w_last_ == 0
                     ? o_.first_hessian_perturbation
                     : std::max(o_.min_hessian_perturbation, o_.perturb_dec_fact * delta_w_last_);
      for (;;) {
        info = build();
        if (info.inertia == stageqp::Inertia::correct) break;
        delta_w_ = raised_delta_w(delta_w_);
        if (delta_w_ > o_.max_hessian_perturbation)
          return fail(
              "no delta_w up to max_hessian_perturbation gives its Newton system the right "
              "inertia");
      }
      delta_w_last_ = delta_w_;
    }
    for (int i = 0; i < m_; ++i)
      if (pos[z(i)] < 0) rhs[i] = c_[i];  // the exact rows
    map_->assemble_vectors(blocks_, cs(qp_grad_), cs(row_shift_), cs(dg_), cs(rhs), shape, *qp_);
    solve_refined_logged();
    dx.resize(n_);
    yplus = yr;
    fixed_mult_.assign(z(n_), 0.0);
    map_->extract(*sol_, cs(dg_), shape, ms(dx), ms(yplus), fixed_mult_);
    map_->jacobian_times(blocks_, cs(dx), ms(jdx));
    ds.resize(ms_);
    for (int r = 0; r < nr; ++r) {
      const int i = rows[z(r)];
      // A dynamics row's multiplier is the QP's (extract); a condensed row's follows from J dx.
      if (kind_[z(i)] != RowKind::dynamics)
        yplus[i] = row_weight_[i] * dg_[i] * jdx[i] + row_shift_[i];
      dp[r] = yplus[i] / sp[r] + a[r];
      dn[r] = -yplus[i] / sn[r] + b[r];
      if (const int j = slack_[z(i)]; j >= 0) ds[j] = (yplus[i] - gphis[j]) / sigma_s_[j];
    }
    if (!dx.allFinite() || !yplus.allFinite()) return fail("its Newton step is not finite");
    dual_steps(dx, ds, dzl, dzu, dvl, dvu);
    for (int r = 0; r < nr; ++r) {
      dzp[r] = mu / pp[r] - zp[r] - zp[r] / pp[r] * dp[r];
      dzn[r] = mu / nn[r] - zn[r] - zn[r] / nn[r] * dn[r];
    }
    // Line search on the phase's filter.
    double amax = fraction_to_boundary(dx, ds, tau),
           adu = dual_fraction_to_boundary(dzl, dzu, dvl, dvu, tau);
    for (int r = 0; r < nr; ++r) {
      if (dp[r] < 0) amax = std::min(amax, -tau * pp[r] / dp[r]);
      if (dn[r] < 0) amax = std::min(amax, -tau * nn[r] / dn[r]);
      if (dzp[r] < 0) adu = std::min(adu, -tau * zp[r] / dzp[r]);
      if (dzn[r] < 0) adu = std::min(adu, -tau * zn[r] / dzn[r]);
    }
    theta_cur_ = theta_r(c_, pp, nn);
    phi_cur_ = phi_r(x_, s_slk_, pp, nn);
    gd_ = qp_grad_.dot(dx) + gphis.dot(ds);
    for (int r = 0; r < nr; ++r) gd_ += (rho - mu / pp[r]) * dp[r] + (rho - mu / nn[r]) * dn[r];
    double amin = o_.gamma_theta;
    if (gd_ < 0) {
      amin = std::min(amin, o_.gamma_phi * theta_cur_ / -gd_);
      if (theta_cur_ <= theta_min_)
        amin =
            std::min(amin, o_.delta * std::pow(theta_cur_, o_.s_theta) / std::pow(-gd_, o_.s_phi));
    }
    amin *= o_.alpha_min_frac;
    double alpha = amax, ft = 0;
    ls_trials_ = 0;
    Accept acc = Accept::no;
    for (;;) {
      ++ls_trials_;
      xt = x_ + alpha * dx;
      st = s_slk_ + alpha * ds;
      pt = pp + alpha * dp;
      nt = nn + alpha * dn;
      if (eval_values(xt, ft, gt)) {
        residual(gt, st, ct);
        const double th = theta_r(ct, pt, nt), ph = phi_r(xt, st, pt, nt);
        if (std::isfinite(th) && std::isfinite(ph)) acc = acceptable(th, ph, alpha);
        if (acc != Accept::no) break;
      }
      alpha *= o_.alpha_red_factor;
      if (alpha < amin) break;
    }
    if (acc == Accept::no) {
      const std::string why = "its line search found no acceptable step above alpha_min (" +
                              std::to_string(amin) + ") after " + std::to_string(ls_trials_) +
                              " trials";
      // Ipopt's second-level restoration (RestoRestorationPhase): x, s and every multiplier
      // stay, p and n take their closed form at the current residuals, which makes the relaxed
      // rows exactly feasible for the phase; the point that failed enters the phase's filter.
      // Twice in a row from the same x it would repeat itself, and a point already feasible for
      // the phase has nothing to reset: the phase fails then.
      if (!o_.resto_second_level || resto_reset_last_ ||
          theta_cur_ <= 1e-2 * std::max(o_.tol, 1e-8))
        return fail(why + (resto_reset_last_ ? ", right after a reset of p and n" : ""));
      add_to_filter(theta_cur_, phi_cur_);
      for (int r = 0; r < nr; ++r) initial_pn(c_[rows[z(r)]], mu, rho, pp[r], nn[r]);
      resto_reset_last_ = true;
      ++n_resto_resets_;
      alpha_char_ = 'R';
      ++iter_;
      continue;
    }
    resto_reset_last_ = false;
    if (acc == Accept::h_type) add_to_filter(theta_cur_, phi_cur_);
    alpha_char_ = acc == Accept::f_type ? 'f' : 'h';
    y_ = yr;  // accept_step moves y_ towards yplus
    accept_step(alpha, adu, dx, ds, yplus, dzl, dzu, dvl, dvu);
    yr = y_;
    x_ = xt;
    s_slk_ = st;
    pp = pt;
    nn = nt;
    zp += adu * dzp;
    zn += adu * dzn;
    for (int r = 0; r < nr; ++r) {
      zp[r] = std::max(std::min(zp[r], o_.kappa_sigma * mu / pp[r]), mu / (o_.kappa_sigma * pp[r]));
      zn[r] = std::max(std::min(zn[r], o_.kappa_sigma * mu / nn[r]), mu / (o_.kappa_sigma * nn[r]));
    }
    f_ = ft;
    g_ = gt;
    c_ = ct;
    dx_ = dx;
    ++iter_;
  }
}

}  // namespace belay::riccati::detail
