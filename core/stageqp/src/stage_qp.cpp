#include "belay/stageqp/stage_qp.hpp"

#include "shape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace belay::stageqp {

StageQp::StageQp(std::vector<StageDims> dims, int np) : dims_(std::move(dims)), np_(np) {
  if (dims_.empty()) throw std::invalid_argument("StageQp: no stages (need at least one)");
  if (np_ < 0) throw std::invalid_argument("StageQp: np = " + std::to_string(np_) + " < 0");
  const int n = n_stages();
  for (int k = 0; k < n; ++k) {
    const StageDims& d = dims_[static_cast<std::size_t>(k)];
    const std::string where = "StageQp: stage " + std::to_string(k) + ": ";
    if (d.nx < 0 || d.nu < 0 || d.ng < 0)
      throw std::invalid_argument(where + "negative size (nx = " + std::to_string(d.nx) +
                                  ", nu = " + std::to_string(d.nu) +
                                  ", ng = " + std::to_string(d.ng) + ")");
    if (k == n - 1 && d.nu != 0)
      throw std::invalid_argument(
          where + "the last stage has no controls, but nu = " + std::to_string(d.nu));
  }
  stages_.resize(dims_.size());
  for (int k = 0; k < n; ++k) {
    const StageDims& d = dims_[static_cast<std::size_t>(k)];
    const int nw = d.nx + d.nu + np_;
    const int nx1 = k + 1 < n ? dims_[static_cast<std::size_t>(k) + 1].nx : 0;
    QpStage& s = stages_[static_cast<std::size_t>(k)];
    s.H = Eigen::MatrixXd::Zero(nw, nw);
    s.h = Eigen::VectorXd::Zero(nw);
    s.A = Eigen::MatrixXd::Zero(nx1, d.nx);
    s.B = Eigen::MatrixXd::Zero(nx1, d.nu);
    s.P = Eigen::MatrixXd::Zero(nx1, np_);
    s.b = Eigen::VectorXd::Zero(nx1);
    s.G = Eigen::MatrixXd::Zero(d.ng, nw);
    s.g = Eigen::VectorXd::Zero(d.ng);
  }
}

int StageQp::n_var() const {
  int n = np_;
  for (const StageDims& d : dims_) n += d.nx + d.nu;
  return n;
}

int StageQp::n_row() const {
  int m = 0;
  for (std::size_t k = 0; k < dims_.size(); ++k) {
    m += dims_[k].ng;
    if (k + 1 < dims_.size()) m += dims_[k + 1].nx;
  }
  return m;
}

QpSolution make_solution(const StageQp& qp) {
  QpSolution s;
  const int n = qp.n_stages();
  s.x.resize(static_cast<std::size_t>(n));
  s.u.resize(static_cast<std::size_t>(n));
  s.nu.resize(static_cast<std::size_t>(n));
  s.lambda.resize(static_cast<std::size_t>(n - 1));
  for (int k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    s.x[i] = Eigen::VectorXd::Zero(qp.dims(k).nx);
    s.u[i] = Eigen::VectorXd::Zero(qp.dims(k).nu);
    s.nu[i] = Eigen::VectorXd::Zero(qp.dims(k).ng);
    if (k + 1 < n) s.lambda[i] = Eigen::VectorXd::Zero(qp.dims(k + 1).nx);
  }
  s.p = Eigen::VectorXd::Zero(qp.np());
  return s;
}

double kkt_residual(const StageQp& qp, const QpSolution& s) {
  const int n = qp.n_stages();
  detail::check_solution("kkt_residual", qp, s);
  const int np = qp.np();
  double res = 0;
  // max that keeps a NaN (std::max would drop it and report a residual that cannot fail).
  auto take = [&res](double v) {
    if (std::isnan(v) || std::isnan(res))
      res = std::numeric_limits<double>::quiet_NaN();
    else
      res = std::max(res, v);
  };
  Eigen::VectorXd grad_p = Eigen::VectorXd::Zero(np);
  for (int k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const StageDims& d = qp.dims(k);
    const QpStage& st = qp[k];
    Eigen::VectorXd w(d.nx + d.nu + np);
    w << s.x[i], s.u[i], s.p;
    // Stationarity over [x_k, u_k, p].
    Eigen::VectorXd r = st.H * w + st.h + st.G.transpose() * s.nu[i];
    if (k + 1 < n) {
      r.head(d.nx) += st.A.transpose() * s.lambda[i];
      r.segment(d.nx, d.nu) += st.B.transpose() * s.lambda[i];
      r.tail(np) += st.P.transpose() * s.lambda[i];
      const Eigen::VectorXd dyn = st.A * s.x[i] + st.B * s.u[i] + st.P * s.p + st.b - s.x[i + 1];
      if (dyn.size() > 0) take(dyn.lpNorm<Eigen::Infinity>());
    }
    if (k > 0) r.head(d.nx) -= s.lambda[i - 1];
    grad_p += r.tail(np);
    if (d.nx + d.nu > 0) take(r.head(d.nx + d.nu).lpNorm<Eigen::Infinity>());
    if (d.ng > 0) take((st.G * w + st.g).lpNorm<Eigen::Infinity>());
  }
  if (np > 0) take(grad_p.lpNorm<Eigen::Infinity>());
  return res;
}

namespace {
// A buffer of at least n entries, kept per thread (kkt_residual_rhs runs in every refinement
// step and must not allocate there).
Eigen::VectorXd& scratch(Eigen::Index n) {
  thread_local Eigen::VectorXd buffer;
  if (buffer.size() < n) buffer.resize(n);
  return buffer;
}
}  // namespace

namespace {
// K s, plus qp's vectors if with_rhs: the two public functions below.
void kkt_times_plus(const StageQp& qp, const QpSolution& s, StageQp& out, bool with_rhs) {
  const int n = qp.n_stages();
  const int np = qp.np();
  for (int k = 0; k < n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const StageDims& d = qp.dims(k);
    const QpStage& st = qp[k];
    QpStage& o = out[k];
    // H [x; u; p] by column blocks: no temporary for the stacked vector (this runs in every
    // refinement step of the interior-point solver).
    if (d.nx > 0)
      o.h.noalias() = st.H.leftCols(d.nx) * s.x[i];
    else
      o.h.setZero();
    if (d.nu > 0) o.h.noalias() += st.H.middleCols(d.nx, d.nu) * s.u[i];
    if (np > 0) o.h.noalias() += st.H.rightCols(np) * s.p;
    if (with_rhs) o.h += st.h;
    // The sums of two products below are evaluated as Eigen evaluates them in one expression
    // (each product on its own, then added elementwise in order), but with the second product
    // in a buffer of this thread's that grows once, instead of a temporary per call.
    if (d.ng > 0) {
      o.h.noalias() += st.G.transpose() * s.nu[i];
      Eigen::VectorXd& t = scratch(d.ng);
      o.g.noalias() = st.G.leftCols(d.nx) * s.x[i];
      t.head(d.ng).noalias() = st.G.middleCols(d.nx, d.nu) * s.u[i];
      o.g += t.head(d.ng);
      if (with_rhs) o.g += st.g;
      if (np > 0) o.g.noalias() += st.G.rightCols(np) * s.p;
    }
    if (k + 1 < n) {
      o.h.head(d.nx).noalias() += st.A.transpose() * s.lambda[i];
      o.h.segment(d.nx, d.nu).noalias() += st.B.transpose() * s.lambda[i];
      if (np > 0) o.h.tail(np).noalias() += st.P.transpose() * s.lambda[i];
      const auto nb = static_cast<Eigen::Index>(o.b.size());
      Eigen::VectorXd& t = scratch(nb);
      o.b.noalias() = st.A * s.x[i];
      t.head(nb).noalias() = st.B * s.u[i];
      o.b += t.head(nb);
      if (with_rhs) o.b += st.b;
      o.b -= s.x[i + 1];
      if (np > 0) o.b.noalias() += st.P * s.p;
    }
    if (k > 0) o.h.head(d.nx) -= s.lambda[i - 1];
  }
  // The p rows are summed over the stages: their residual once, at stage 0.
  if (np > 0)
    for (int k = 1; k < n; ++k) {
      out[0].h.tail(np) += out[k].h.tail(np);
      out[k].h.tail(np).setZero();
    }
}
}  // namespace

void kkt_residual_rhs(const StageQp& qp, const QpSolution& s, StageQp& out) {
  detail::check_solution("kkt_residual_rhs", qp, s);
  kkt_times_plus(qp, s, out, true);
}

double max_abs_rhs(const StageQp& qp) {
  double v = 0;
  auto take = [&v](const Eigen::VectorXd& e) {
    if (e.size() == 0) return;
    const double a = e.lpNorm<Eigen::Infinity>();
    v = std::isnan(a) || std::isnan(v) ? a + v : std::max(v, a);
  };
  for (int k = 0; k < qp.n_stages(); ++k) {
    take(qp[k].h);
    take(qp[k].b);
    take(qp[k].g);
  }
  return v;
}

void kkt_product(const StageQp& qp, const QpSolution& s, StageQp& out) {
  detail::check_solution("kkt_product", qp, s);
  kkt_times_plus(qp, s, out, false);
}

}  // namespace belay::stageqp
