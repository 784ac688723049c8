#include "belay/stageqp/stage_qp.hpp"

#include "belay/stageqp/stage_threads.hpp"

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
// step and must not allocate there). A loop over the stages asks for the largest stage's size
// (scratch_size) before its first stage: on several threads any thread may get any stage, and a
// buffer that grew stage by stage would allocate whenever a thread first met a larger one.
Eigen::VectorXd& scratch(Eigen::Index n) {
  thread_local Eigen::VectorXd buffer;
  if (buffer.size() < n) buffer.resize(n);
  return buffer;
}
Eigen::Index scratch_size(const StageQp& qp) {
  Eigen::Index n = 0;
  for (int k = 0; k < qp.n_stages(); ++k)
    n = std::max<Eigen::Index>({n, qp.dims(k).ng, static_cast<Eigen::Index>(qp[k].b.size())});
  return n;
}
}  // namespace

namespace {
// Stage k's part of K s, plus qp's vectors if with_rhs (kkt_residual_rhs and kkt_product below);
// its p rows are not yet summed: sum_p_rows() does that once every stage is done.
void kkt_times_plus_stage(const StageQp& qp, const QpSolution& s, StageQp& out, bool with_rhs,
                          int k, Eigen::VectorXd& t) {
  const int n = qp.n_stages();
  const int np = qp.np();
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
void sum_p_rows(StageQp& out) {
  const int np = out.np();
  if (np > 0)
    for (int k = 1; k < out.n_stages(); ++k) {
      out[0].h.tail(np) += out[k].h.tail(np);
      out[k].h.tail(np).setZero();
    }
}

void kkt_times_plus(const StageQp& qp, const QpSolution& s, StageQp& out, bool with_rhs,
                    StageThreads* threads) {
  const Eigen::Index need = scratch_size(qp);
  for_stages(threads, qp, [&](int, int begin, int end) {
    Eigen::VectorXd& t = scratch(need);
    for (int k = begin; k < end; ++k) kkt_times_plus_stage(qp, s, out, with_rhs, k, t);
  });
  sum_p_rows(out);
}
}  // namespace

BackwardErrorWork::BackwardErrorWork(const StageQp& shape)
    : scale(shape.all_dims(), shape.np()), rows(shape.all_dims(), shape.np()), p_rhs(shape.np()) {}

namespace {
// The largest |entry| of a solution's vectors.
double max_abs_solution(const QpSolution& s) {
  double v = 0;
  detail::each_solution_vector(s, [&v](const Eigen::VectorXd& e) {
    if (e.size() > 0) v = std::max(v, e.cwiseAbs().maxCoeff());
  });
  return v;
}

// c += |M| |v| and c_j += |M_j|' |v|, column by column: no copy of |M| (a copy would double the
// memory a product streams through, which on B4's QPs, 9 MB, no longer fits the cache). With
// W also d += |M| 1 (d_j += sum |M_j|), from the same pass over M: each column is read from
// memory once and its second use is in L1.
template <bool W, class M, class V, class C, class D>
void add_abs_product(const M& m, const V& v, C&& c, D&& d) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    const auto a = m.col(j).cwiseAbs();
    c += a * std::abs(v(j));
    if constexpr (W) d += a;
  }
}
template <bool W, class M, class V, class C, class D>
void add_abs_transposed_product(const M& m, const V& v, C&& c, D&& d) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    const auto a = m.col(j).cwiseAbs();
    c(j) += a.dot(v.cwiseAbs());
    if constexpr (W) d(j) += a.sum();
  }
}

// Stage k's |K| |s| + |rhs| in cq and, with W, |K| 1 in rq, laid out as kkt_residual_rhs's
// residual (the p rows then summed at stage 0 by sum_p_rows). One pass over the matrices for both.
template <bool W>
void kkt_abs_scale_stage(const StageQp& qp, const QpSolution& s, StageQp& cq, StageQp& rq, int k) {
  const int n = qp.n_stages();
  const int np = qp.np();
  const auto i = static_cast<std::size_t>(k);
  const StageDims& d = qp.dims(k);
  const QpStage& st = qp[k];
  QpStage& c = cq[k];
  QpStage& r = rq[k];  // not written unless W
  c.h = st.h.cwiseAbs();
  c.g = st.g.cwiseAbs();
  if constexpr (W) {
    r.h.setZero();
    r.g.setZero();
  }
  add_abs_product<W>(st.H.leftCols(d.nx), s.x[i], c.h, r.h);
  add_abs_product<W>(st.H.middleCols(d.nx, d.nu), s.u[i], c.h, r.h);
  add_abs_product<W>(st.H.rightCols(np), s.p, c.h, r.h);
  if (d.ng > 0) {
    add_abs_transposed_product<W>(st.G, s.nu[i], c.h, r.h);
    add_abs_product<W>(st.G.leftCols(d.nx), s.x[i], c.g, r.g);
    add_abs_product<W>(st.G.middleCols(d.nx, d.nu), s.u[i], c.g, r.g);
    add_abs_product<W>(st.G.rightCols(np), s.p, c.g, r.g);
  }
  if (k + 1 < n) {
    add_abs_transposed_product<W>(st.A, s.lambda[i], c.h.head(d.nx), r.h.head(d.nx));
    add_abs_transposed_product<W>(st.B, s.lambda[i], c.h.segment(d.nx, d.nu),
                                  r.h.segment(d.nx, d.nu));
    add_abs_transposed_product<W>(st.P, s.lambda[i], c.h.tail(np), r.h.tail(np));
    c.b = s.x[i + 1].cwiseAbs() + st.b.cwiseAbs();  // the -I on x_{k+1}
    if constexpr (W) r.b.setOnes();
    add_abs_product<W>(st.A, s.x[i], c.b, r.b);
    add_abs_product<W>(st.B, s.u[i], c.b, r.b);
    add_abs_product<W>(st.P, s.p, c.b, r.b);
  }
  if (k > 0) {  // the -I on lambda_{k-1}
    c.h.head(d.nx) += s.lambda[i - 1].cwiseAbs();
    if constexpr (W) r.h.head(d.nx).array() += 1.0;
  }
}
}  // namespace

namespace {
// Stage k's |K| |s| + |rhs| (and |K| 1 unless same_matrix) into work.
void scale_stage(const StageQp& qp, const QpSolution& s, BackwardErrorWork& work, bool same_matrix,
                 int k) {
  if (same_matrix)
    kkt_abs_scale_stage<false>(qp, s, work.scale, work.rows, k);
  else
    kkt_abs_scale_stage<true>(qp, s, work.scale, work.rows, k);
}

// After every stage's scale_stage(): the p rows summed, and the cancelling rows' fallback.
void finish_scale(const StageQp& qp, const QpSolution& s, BackwardErrorWork& work,
                  bool same_matrix) {
  sum_p_rows(work.scale);
  if (!same_matrix) sum_p_rows(work.rows);
  const double smax = max_abs_solution(s);
  const double tau = 1000.0 * (qp.n_var() + qp.n_row()) * std::numeric_limits<double>::epsilon();
  using Seg = Eigen::Ref<const Eigen::VectorXd>;
  // Arioli, Demmel and Duff's two sets: where |K| |s| + |rhs| is tiny against the row's size
  // times |s|'s (a row whose terms cancel to near zero), the row is measured normwise.
  auto finish = [&](Eigen::Ref<Eigen::VectorXd> c, const Seg& d, const Seg& rhs) {
    if (c.size() == 0) return;
    const auto dn = d.array() * smax + rhs.array().abs();
    c = (c.array() > tau * dn).select(c.array(), dn).matrix();
  };
  // The p rows' right-hand side is the sum over the stages (their residual is at stage 0; at
  // the other stages it is zero and so is their ratio).
  const int np = qp.np();
  if (np > 0) {
    work.p_rhs = qp[0].h.tail(np).cwiseAbs();
    for (int k = 1; k < qp.n_stages(); ++k) work.p_rhs += qp[k].h.tail(np).cwiseAbs();
  }
  for (int k = 0; k < qp.n_stages(); ++k) {
    QpStage& c = work.scale[k];
    const QpStage& d = work.rows[k];
    const Eigen::Index nw = c.h.size() - np;
    finish(c.h.head(nw), d.h.head(nw), qp[k].h.head(nw));
    if (k == 0 && np > 0) finish(c.h.tail(np), d.h.tail(np), work.p_rhs);
    finish(c.b, d.b, qp[k].b);
    finish(c.g, d.g, qp[k].g);
  }
}

// backward_error_scale without the check of s's shape (its callers have made it).
void scale_for(const StageQp& qp, const QpSolution& s, BackwardErrorWork& work, bool same_matrix,
               StageThreads* threads) {
  for_stages(threads, qp, [&](int, int begin, int end) {
    for (int k = begin; k < end; ++k) scale_stage(qp, s, work, same_matrix, k);
  });
  finish_scale(qp, s, work, same_matrix);
}
}  // namespace

void backward_error_scale(const StageQp& qp, const QpSolution& s, BackwardErrorWork& work,
                          bool same_matrix, StageThreads* threads) {
  detail::check_solution("backward_error_scale", qp, s);
  scale_for(qp, s, work, same_matrix, threads);
}

double backward_error(const StageQp& residual, const BackwardErrorWork& work) {
  if (residual.n_stages() != work.scale.n_stages())
    throw std::invalid_argument("backward_error: the residual's shape is not the scale's");
  double w = 0;
  bool nan = false;
  auto take = [&](const Eigen::VectorXd& r, const Eigen::VectorXd& den) {
    if (r.size() == 0) return;
    if (r.size() != den.size())
      throw std::invalid_argument("backward_error: the residual's shape is not the scale's");
    // A zero residual counts 0 (also where its row's scale is 0: nothing to explain).
    const auto a = r.array().abs();
    const auto q = (a == 0).select(Eigen::ArrayXd::Zero(r.size()), a / den.array());
    if (q.isNaN().any())
      nan = true;
    else
      w = std::max(w, q.maxCoeff());
  };
  for (int k = 0; k < residual.n_stages(); ++k) {
    take(residual[k].h, work.scale[k].h);
    take(residual[k].b, work.scale[k].b);
    take(residual[k].g, work.scale[k].g);
  }
  return nan ? std::numeric_limits<double>::quiet_NaN() : w;
}

double kkt_residual_backward(const StageQp& qp, const QpSolution& s, StageQp& out,
                             BackwardErrorWork& work, bool same_matrix, StageThreads* threads) {
  detail::check_solution("kkt_residual_backward", qp, s);
  // Stage by stage, the residual and then the scale: the second pass over a stage's matrices
  // finds them in the cache (the bits are those of the two passes one after the other).
  const Eigen::Index need = scratch_size(qp);
  for_stages(threads, qp, [&](int, int begin, int end) {
    Eigen::VectorXd& t = scratch(need);
    for (int k = begin; k < end; ++k) {
      kkt_times_plus_stage(qp, s, out, true, k, t);
      scale_stage(qp, s, work, same_matrix, k);
    }
  });
  sum_p_rows(out);
  finish_scale(qp, s, work, same_matrix);
  return backward_error(out, work);
}

void kkt_residual_rhs(const StageQp& qp, const QpSolution& s, StageQp& out, StageThreads* threads) {
  detail::check_solution("kkt_residual_rhs", qp, s);
  kkt_times_plus(qp, s, out, true, threads);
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

void reserve_scratch(const StageQp& shape, StageThreads* threads) {
  const Eigen::Index need = scratch_size(shape);
  if (threads)
    threads->on_every_thread([need](int) { scratch(need); });
  else
    scratch(need);
}

void kkt_product(const StageQp& qp, const QpSolution& s, StageQp& out, StageThreads* threads) {
  detail::check_solution("kkt_product", qp, s);
  kkt_times_plus(qp, s, out, false, threads);
}

const char* build_target() {
  return BELAY_STAGEQP_BUILD;
}

}  // namespace belay::stageqp
