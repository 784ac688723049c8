#include "stage_map.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace belay::riccati::detail {

namespace {
std::size_t z(int i) {
  return static_cast<std::size_t>(i);
}
}  // namespace

StageMap::StageMap(nlp::StageStructure& s, std::vector<RowKind> row_kind, std::vector<bool> fixed)
    : s_(s), kind_(std::move(row_kind)), fixed_(std::move(fixed)) {
  if (!s.explicit_dynamics())
    throw std::invalid_argument(
        "the riccati solver needs explicit dynamics (x_{k+1} = F_k(x_k, u_k, p), multiple "
        "shooting); this problem's dynamics rows are implicit (a collocation transcription)");
  n_ = static_cast<int>(fixed_.size());
  m_ = static_cast<int>(kind_.size());
  const nlp::Range par = s.parameters();
  np_ = par.size;
  const int K = s.n_stages();
  stages_.resize(z(K));
  for (int k = 0; k < K; ++k) {
    Stage& st = stages_[z(k)];
    st.info = s.stage(k);
    const nlp::StageInfo& in = st.info;
    if (in.np != 0 && in.np != np_)
      throw std::invalid_argument("stage " + std::to_string(k) + " has " + std::to_string(in.np) +
                                  " parameters, the problem " + std::to_string(np_));
    for (int j = 0; j < in.x.size; ++j) st.wvar.push_back(in.x.offset + j);
    for (int j = 0; j < in.u.size; ++j) st.wvar.push_back(in.u.offset + j);
    for (int j = 0; j < np_; ++j) st.wvar.push_back(par.offset + j);
    st.vcol_to_w.assign(z(in.nv()), -1);
    for (int c = 0; c < in.x.size + in.u.size; ++c) st.vcol_to_w[z(c)] = c;
    for (int j = 0; j < in.np; ++j) st.vcol_to_w[z(in.col_p() + j)] = in.x.size + in.u.size + j;
    for (int r : in.dynamics_rows)
      if (kind_[z(r)] != RowKind::dynamics)
        throw std::invalid_argument("row " + std::to_string(r) + " couples stage " +
                                    std::to_string(k) +
                                    " to the next one but is not an equality: the riccati "
                                    "solver needs dynamics rows F_k - x_{k+1} = 0");
    for (std::size_t i = 0; i < in.rows.size(); ++i) {
      const RowKind rk = kind_[z(in.rows[i])];
      if (rk == RowKind::inequality)
        st.ineq_pos.push_back(static_cast<int>(i));
      else
        st.eq_pos.push_back(static_cast<int>(i));
    }
    for (std::size_t w = 0; w < st.wvar.size(); ++w) {
      const bool is_p = static_cast<int>(w) >= in.x.size + in.u.size;
      if (is_p && k != 0) continue;  // p's fixed rows live at stage 0
      if (fixed_[z(st.wvar[w])]) st.fixed_w.push_back(static_cast<int>(w));
    }
  }
  Eigen::Index nv = 0, nrow = 0, nc = 0, ncol = 0;
  for (const Stage& st : stages_) {
    const nlp::StageInfo& in = st.info;
    nv = std::max<Eigen::Index>(nv, in.nv());
    nrow = std::max<Eigen::Index>({nrow, in.nx_next, static_cast<Eigen::Index>(in.rows.size())});
    nc = std::max<Eigen::Index>(nc, static_cast<Eigen::Index>(in.rows.size()));
    ncol = std::max<Eigen::Index>(ncol, static_cast<Eigen::Index>(st.wvar.size()) + in.nx_next);
  }
  scratch_.resize(1);
  scratch_[0].vk.resize(nv);
  scratch_[0].rows.resize(nrow);
  scratch_[0].rows2.resize(nrow);
  scratch_[0].jw.resize(nc, ncol);
}

// The relaxed shape's extra controls r_k (one per dynamics row), and where a w column (the NLP's
// [x, u, p] of the stage) sits among the QP's [x, u, r, p].
static int extra_controls(const nlp::StageInfo& in, Shape shape) {
  return shape == Shape::relaxed ? in.nx_next : 0;
}
static int qp_col(const nlp::StageInfo& in, Shape shape, int w) {
  return w < in.x.size + in.u.size ? w : w + extra_controls(in, shape);
}

stageqp::StageQp StageMap::make_qp(Shape shape) const {
  std::vector<stageqp::StageDims> dims;
  for (const Stage& st : stages_) {
    const int ng = static_cast<int>(st.fixed_w.size()) +
                   (shape == Shape::hard ? static_cast<int>(st.eq_pos.size()) : 0);
    const int nr = extra_controls(st.info, shape);
    dims.push_back({st.info.x.size, st.info.u.size + nr, ng});
  }
  return stageqp::StageQp(std::move(dims), np_);
}

// The w columns of a v_k-block: [x, u] are v's first columns, p its last (x_{k+1} between). In the
// relaxed shape the extra controls r sit between u and p; they have no NLP column.
template <class Src, class Dst>
static void copy_w_cols(const nlp::StageInfo& in, const Src& src, Dst&& dst) {
  const int nxu = in.x.size + in.u.size;
  dst.leftCols(nxu) = src.leftCols(nxu);
  if (in.np > 0) dst.rightCols(in.np) = src.middleCols(in.col_p(), in.np);
}

StageMap::Layout StageMap::layout(std::size_t k, Shape shape) const {
  const Stage& st = stages_[k];
  return {st, static_cast<int>(st.wvar.size()), st.info.x.size + st.info.u.size,
          extra_controls(st.info, shape)};
}

void StageMap::set_threads(stageqp::StageThreads* threads) {
  threads_ = threads;
  const std::size_t n = threads ? z(threads->size()) : 1;
  if (scratch_.size() < n) scratch_.resize(n, scratch_[0]);
}

void StageMap::assemble_matrices(const std::vector<nlp::StageBlocks>& blocks, const Condensed& c,
                                 Shape shape, stageqp::StageQp& qp) const {
  // The first assembly checks the Hessian's pattern and may throw: on the caller's thread.
  stageqp::for_stages(checked_hessian_ ? threads_ : nullptr, qp, [&](int t, int begin, int end) {
    for (std::size_t k = z(begin); k < z(end); ++k)
      stage_matrices(k, blocks[k], c, shape, qp[static_cast<int>(k)], scratch_[z(t)]);
  });
  checked_hessian_ = true;
}

void StageMap::stage_matrices(std::size_t k, const nlp::StageBlocks& b, const Condensed& c,
                              Shape shape, stageqp::QpStage& q, Scratch& sc) const {
  const bool soft = shape != Shape::hard;
  const Layout l = layout(k, shape);
  const Stage& st = l.st;
  const nlp::StageInfo& in = st.info;
  const int nw = l.nw, nxu = l.nxu, nr = l.nr;
  auto col = [&](int w) { return qp_col(in, shape, w); };
  // The Lagrangian Hessian over w. Explicit dynamics put nothing on x_{k+1}; a cost term over
  // x_{k+1} would couple two stages (checked at the first assembly: the pattern is fixed).
  if (!checked_hessian_) {
    if (in.nx_next > 0 && !b.hessian.middleCols(in.col_next(), in.nx_next).isZero(0))
      throw std::invalid_argument("stage " + std::to_string(k) +
                                  "'s Lagrangian Hessian involves x_{k+1}: the riccati solver "
                                  "needs every cost term inside one stage");
  }
  if (in.np != np_ || nr > 0) q.H.setZero();  // a stage that does not see p; r's blocks
  copy_w_cols(in, b.hessian.topRows(nxu), q.H.topRows(nxu));
  if (in.np > 0) copy_w_cols(in, b.hessian.middleRows(in.col_p(), in.np), q.H.bottomRows(np_));
  for (int w = 0; w < nw; ++w) {
    const bool is_p = w >= nxu;
    if (!is_p || k == 0) q.H(col(w), col(w)) += c.diag[z(st.wvar[z(w)])];
  }
  for (int i = 0; i < nr; ++i) {
    const int row = in.dynamics_rows[z(i)];
    q.H(nxu + i, nxu + i) = c.row_weight[z(row)] * c.row_scale[z(row)] * c.row_scale[z(row)];
  }
  // Condensed rows: (s_i J_i)' weight_i (s_i J_i) over w, as one rank-r update.
  const int nc = static_cast<int>(st.ineq_pos.size() + (soft ? st.eq_pos.size() : 0));
  if (nc > 0) {
    auto jw = sc.jw.topLeftCorner(nc, nw + nr);  // (sized for the largest stage)
    if (in.np != np_ || nr > 0) jw.setZero();
    int r = 0;
    auto add = [&](int pos) {
      const int row = in.rows[z(pos)];
      const double wgt = c.row_weight[z(row)] * c.row_scale[z(row)] * c.row_scale[z(row)];
      copy_w_cols(in, b.g_jacobian.row(pos), jw.row(r));
      jw.row(r) *= std::sqrt(wgt);
      ++r;
    };
    for (int pos : st.ineq_pos) add(pos);
    if (soft)
      for (int pos : st.eq_pos) add(pos);
    q.H.selfadjointView<Eigen::Lower>().rankUpdate(jw.transpose());
  }
  q.H.triangularView<Eigen::StrictlyUpper>() = q.H.transpose();
  // Dynamics, unscaled: the x_k, u_k and p columns of F_k - x_{k+1}.
  if (in.nx_next > 0) {
    q.A = b.dynamics_jacobian.block(0, in.col_x(), in.nx_next, in.x.size);
    q.B.leftCols(in.u.size) = b.dynamics_jacobian.block(0, in.col_u(), in.nx_next, in.u.size);
    if (nr > 0) q.B.rightCols(nr).setIdentity();
    if (np_ > 0) q.P = b.dynamics_jacobian.block(0, in.col_p(), in.nx_next, in.np);
  }
  // Hard rows: fixed variables, then (delta_c = 0) the equality rows, scaled.
  q.G.setZero();
  int row = 0;
  for (int w : st.fixed_w) q.G(row++, col(w)) = 1;
  if (!soft) {
    for (int pos : st.eq_pos) {
      copy_w_cols(in, b.g_jacobian.row(pos), q.G.row(row));
      q.G.row(row) *= c.row_scale[z(in.rows[z(pos)])];
      ++row;
    }
  }
}

void StageMap::assemble_vectors(const std::vector<nlp::StageBlocks>& blocks,
                                std::span<const double> grad, std::span<const double> row_shift,
                                std::span<const double> row_scale, std::span<const double> rhs,
                                Shape shape, stageqp::StageQp& qp) const {
  stageqp::for_stages(threads_, qp, [&](int, int begin, int end) {
    for (std::size_t k = z(begin); k < z(end); ++k)
      stage_vectors(k, blocks[k], grad, row_shift, row_scale, rhs, shape, qp[static_cast<int>(k)]);
  });
}

void StageMap::stage_vectors(std::size_t k, const nlp::StageBlocks& b, std::span<const double> grad,
                             std::span<const double> row_shift, std::span<const double> row_scale,
                             std::span<const double> rhs, Shape shape, stageqp::QpStage& q) const {
  const bool soft = shape != Shape::hard;
  const Layout l = layout(k, shape);
  const Stage& st = l.st;
  const nlp::StageInfo& in = st.info;
  const int nw = l.nw, nxu = l.nxu, nr = l.nr;
  auto col = [&](int w) { return qp_col(in, shape, w); };
  for (int w = 0; w < nw; ++w) {
    const bool is_p = w >= nxu;
    q.h[col(w)] = (!is_p || k == 0) ? grad[z(st.wvar[z(w)])] : 0.0;
  }
  q.h.segment(nxu, nr).setZero();
  auto shift = [&](int pos) {
    const int r = in.rows[z(pos)];
    const double t = row_shift[z(r)] * row_scale[z(r)];
    if (t == 0) return;
    for (int a = 0; a < in.nv(); ++a) {
      const double v = b.g_jacobian(pos, a);
      if (v != 0) q.h[col(st.vcol_to_w[z(a)])] += t * v;
    }
  };
  for (int pos : st.ineq_pos) shift(pos);
  if (soft)
    for (int pos : st.eq_pos) shift(pos);
  for (int i = 0; i < in.nx_next; ++i) {
    const int r = in.dynamics_rows[z(i)];
    q.b[i] = rhs[z(r)] / row_scale[z(r)];
  }
  int row = 0;
  for (std::size_t f = 0; f < st.fixed_w.size(); ++f) q.g[row++] = 0;
  if (!soft)
    for (int pos : st.eq_pos) q.g[row++] = rhs[z(in.rows[z(pos)])];
}

void StageMap::extract(const stageqp::QpSolution& s, std::span<const double> row_scale, Shape shape,
                       std::span<double> dx, std::span<double> y,
                       std::span<double> fixed_mult) const {
  const bool soft = shape != Shape::hard;
  for (std::size_t k = 0; k < stages_.size(); ++k) {
    const Stage& st = stages_[k];
    const nlp::StageInfo& in = st.info;
    for (int j = 0; j < in.x.size; ++j) dx[z(in.x.offset + j)] = s.x[k][j];
    for (int j = 0; j < in.u.size; ++j) dx[z(in.u.offset + j)] = s.u[k][j];
    for (int i = 0; i < in.nx_next; ++i) {
      const int r = in.dynamics_rows[z(i)];
      y[z(r)] = s.lambda[k][i] / row_scale[z(r)];
    }
    int row = 0;
    for (int w : st.fixed_w) fixed_mult[z(st.wvar[z(w)])] = s.nu[k][row++];
    if (!soft)
      for (int pos : st.eq_pos) y[z(in.rows[z(pos)])] = s.nu[k][row++];
  }
  const nlp::Range par = s_.parameters();
  for (int j = 0; j < par.size; ++j) dx[z(par.offset + j)] = s.p[j];
}

void StageMap::jacobian_times(const std::vector<nlp::StageBlocks>& blocks,
                              std::span<const double> v, std::span<double> out) const {
  stageqp::for_items(threads_, n_stages(), [&](int t, int begin, int end) {
    for (std::size_t k = z(begin); k < z(end); ++k)
      stage_jacobian_times(k, blocks[k], v, out, scratch_[z(t)]);
  });
}

void StageMap::stage_jacobian_times(std::size_t k, const nlp::StageBlocks& b,
                                    std::span<const double> v, std::span<double> out,
                                    Scratch& sc) const {
  const nlp::Range par = s_.parameters();
  const nlp::StageInfo& in = stages_[k].info;
  auto vk = sc.vk.head(in.nv());
  for (int j = 0; j < in.x.size; ++j) vk[in.col_x() + j] = v[z(in.x.offset + j)];
  for (int j = 0; j < in.u.size; ++j) vk[in.col_u() + j] = v[z(in.u.offset + j)];
  if (in.nx_next > 0) {
    const nlp::StageInfo& nx = stages_[k + 1].info;
    for (int j = 0; j < in.nx_next; ++j) vk[in.col_next() + j] = v[z(nx.x.offset + j)];
  }
  for (int j = 0; j < in.np; ++j) vk[in.col_p() + j] = v[z(par.offset + j)];
  auto d = sc.rows.head(in.nx_next);
  d.noalias() = b.dynamics_jacobian * vk;
  for (int i = 0; i < in.nx_next; ++i) out[z(in.dynamics_rows[z(i)])] = d[i];
  auto g = sc.rows.head(static_cast<Eigen::Index>(in.rows.size()));
  g.noalias() = b.g_jacobian * vk;
  for (std::size_t i = 0; i < in.rows.size(); ++i)
    out[z(in.rows[i])] = g[static_cast<Eigen::Index>(i)];
}

void StageMap::jacobian_transpose_times(const std::vector<nlp::StageBlocks>& blocks,
                                        std::span<const double> y, std::span<double> out) const {
  std::fill(out.begin(), out.end(), 0.0);
  const nlp::Range par = s_.parameters();
  for (std::size_t k = 0; k < stages_.size(); ++k) {
    const nlp::StageInfo& in = stages_[k].info;
    Scratch& sc = scratch_[0];
    auto yd = sc.rows.head(in.nx_next);
    for (int i = 0; i < in.nx_next; ++i) yd[i] = y[z(in.dynamics_rows[z(i)])];
    auto yg = sc.rows2.head(static_cast<Eigen::Index>(in.rows.size()));
    for (std::size_t i = 0; i < in.rows.size(); ++i)
      yg[static_cast<Eigen::Index>(i)] = y[z(in.rows[i])];
    // What Eigen makes of t = Jd' yd + Jg' yg (the first product, then the second added by the
    // same kernel), into a buffer.
    auto t = sc.vk.head(in.nv());
    t.noalias() = blocks[k].dynamics_jacobian.transpose() * yd;
    t.noalias() += blocks[k].g_jacobian.transpose() * yg;
    for (int j = 0; j < in.x.size; ++j) out[z(in.x.offset + j)] += t[in.col_x() + j];
    for (int j = 0; j < in.u.size; ++j) out[z(in.u.offset + j)] += t[in.col_u() + j];
    if (in.nx_next > 0) {
      const nlp::StageInfo& nx = stages_[k + 1].info;
      for (int j = 0; j < in.nx_next; ++j) out[z(nx.x.offset + j)] += t[in.col_next() + j];
    }
    for (int j = 0; j < in.np; ++j) out[z(par.offset + j)] += t[in.col_p() + j];
  }
}

}  // namespace belay::riccati::detail
