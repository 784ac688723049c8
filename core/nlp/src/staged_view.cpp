#include "staged_view.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <stdexcept>

namespace belay::nlp {

namespace {

bool finite(const StageBlocks& b, bool values, bool derivatives) {
  if (values && !(b.dynamics.allFinite() && b.g.allFinite() && std::isfinite(b.cost))) return false;
  return !derivatives ||
         (b.dynamics_jacobian.allFinite() && b.g_jacobian.allFinite() && b.gradient.allFinite());
}

std::string rows_text(int row0, int ng) {
  if (ng == 0) return "a cost";
  return ng == 1 ? "row " + std::to_string(row0)
                 : "rows " + std::to_string(row0) + ".." + std::to_string(row0 + ng - 1);
}

}  // namespace

std::unique_ptr<StagedView> StagedView::place(StagedProblem& p, std::string& why) {
  std::unique_ptr<StagedView> v(new StagedView(p));
  v->params_ = p.stage_params_;
  v->explicit_ = p.explicit_dynamics_;
  const int K = static_cast<int>(p.stage_decl_.size());

  // Who owns each variable: stage * 2 + (0 for x, 1 for u), or -1 for a parameter.
  std::vector<int> owner(static_cast<std::size_t>(p.n_var_), INT_MIN);
  auto claim = [&](Range r, int who, const std::string& what) {
    if (r.size < 0 || r.offset < 0 || r.end() > p.n_var_) {
      why = what + " [" + std::to_string(r.offset) + ", " + std::to_string(r.end()) +
            ") is outside the " + std::to_string(p.n_var_) + " variables";
      return false;
    }
    for (int i = r.offset; i < r.end(); ++i) {
      if (owner[static_cast<std::size_t>(i)] != INT_MIN) {
        why = "variable " + std::to_string(i) + " is declared twice (again in " + what + ")";
        return false;
      }
      owner[static_cast<std::size_t>(i)] = who;
    }
    return true;
  };
  for (int k = 0; k < K; ++k) {
    const auto& d = p.stage_decl_[static_cast<std::size_t>(k)];
    if (!claim(d.x, 2 * k, "x of stage " + std::to_string(k)) ||
        !claim(d.u, 2 * k + 1, "u of stage " + std::to_string(k)))
      return nullptr;
  }
  if (!claim(v->params_, -1, "the parameters")) return nullptr;
  for (int i = 0; i < p.n_var_; ++i)
    if (owner[static_cast<std::size_t>(i)] == INT_MIN) {
      why = "variable " + std::to_string(i) + " belongs to no stage and is no parameter";
      return nullptr;
    }

  v->stages_.resize(static_cast<std::size_t>(K));
  for (int k = 0; k < K; ++k) {
    StageInfo& s = v->stages_[static_cast<std::size_t>(k)];
    s.x = p.stage_decl_[static_cast<std::size_t>(k)].x;
    s.u = p.stage_decl_[static_cast<std::size_t>(k)].u;
    s.nx_next = k + 1 < K ? p.stage_decl_[static_cast<std::size_t>(k) + 1].x.size : 0;
    s.np = v->params_.size;
  }

  for (int i = 0; i < p.n_instances(); ++i) {
    const auto& in = p.instances_[static_cast<std::size_t>(i)];
    const auto& blk = p.blocks_[static_cast<std::size_t>(in.block)];
    int lo = INT_MAX, hi = -1;
    bool next_u = false;  // reads the u of a later stage
    for (int var : in.vars) {
      const int o = owner[static_cast<std::size_t>(var)];
      if (o < 0) continue;
      lo = std::min(lo, o / 2);
      hi = std::max(hi, o / 2);
    }
    if (hi < 0) lo = hi = 0;  // parameters only: any stage will do
    for (int var : in.vars) {
      const int o = owner[static_cast<std::size_t>(var)];
      if (o >= 0 && o / 2 > lo && o % 2 == 1) next_u = true;
    }
    if (hi > lo + 1 || next_u) {
      why = "the instance of '" + blk.family + "' (" + rows_text(in.row0, blk.ng) +
            ") reads variables of stages " + std::to_string(lo) + " and " + std::to_string(hi) +
            (next_u ? " beyond x_" + std::to_string(lo + 1) : std::string()) +
            ": only dynamics rows may couple stage k to k+1, and only through x_{k+1}";
      return nullptr;
    }
    Placed pl;
    pl.instance = i;
    pl.stage = lo;
    pl.dynamics = hi == lo + 1 && blk.ng > 0;
    StageInfo& s = v->stages_[static_cast<std::size_t>(lo)];
    std::vector<int>& rows = pl.dynamics ? s.dynamics_rows : s.rows;
    pl.row_pos = static_cast<int>(rows.size());
    for (int r = 0; r < blk.ng; ++r) rows.push_back(in.row0 + r);
    pl.col.reserve(in.vars.size());
    for (int var : in.vars) {
      const int o = owner[static_cast<std::size_t>(var)];
      if (o < 0)
        pl.col.push_back(s.col_p() + (var - v->params_.offset));
      else if (o / 2 > lo)
        pl.col.push_back(s.col_next() +
                         (var - v->stages_[static_cast<std::size_t>(lo) + 1].x.offset));
      else if (o % 2 == 0)
        pl.col.push_back(s.col_x() + (var - s.x.offset));
      else
        pl.col.push_back(s.col_u() + (var - s.u.offset));
    }
    v->placed_.push_back(std::move(pl));
  }
  if (v->explicit_) v->check_explicit();
  // The Hessian's written columns, as runs.
  std::vector<std::vector<char>> touched(static_cast<std::size_t>(K));
  for (int k = 0; k < K; ++k)
    touched[static_cast<std::size_t>(k)].assign(
        static_cast<std::size_t>(v->stages_[static_cast<std::size_t>(k)].nv()), 0);
  for (const Placed& pl : v->placed_) {
    const auto& blk = p.blocks_[static_cast<std::size_t>(
        p.instances_[static_cast<std::size_t>(pl.instance)].block)];
    auto& t = touched[static_cast<std::size_t>(pl.stage)];
    for (std::size_t n = 0; n < blk.hess_row.size(); ++n) {
      t[static_cast<std::size_t>(pl.col[static_cast<std::size_t>(blk.hess_row[n])])] = 1;
      t[static_cast<std::size_t>(pl.col[static_cast<std::size_t>(blk.hess_col[n])])] = 1;
    }
  }
  v->hess_runs_.resize(static_cast<std::size_t>(K));
  for (int k = 0; k < K; ++k) {
    const auto& t = touched[static_cast<std::size_t>(k)];
    auto& runs = v->hess_runs_[static_cast<std::size_t>(k)];
    for (int c = 0; c < static_cast<int>(t.size()); ++c) {
      if (!t[static_cast<std::size_t>(c)]) continue;
      if (!runs.empty() && runs.back().end() == c)
        ++runs.back().size;
      else
        runs.push_back({c, 1});
    }
  }
  return v;
}

// Explicit dynamics: per stage exactly nx_{k+1} dynamics rows, row j reading x_{k+1}[j] and no
// other entry of x_{k+1}, and no Hessian entry in x_{k+1}.
void StagedView::check_explicit() const {
  auto fail = [](int k, const std::string& what) {
    throw std::logic_error("nlp::StagedProblem: the dynamics of stage " + std::to_string(k) +
                           " are not explicit (F_k - x_{k+1}): " + what);
  };
  std::vector<std::vector<int>> hits(stages_.size());
  for (std::size_t k = 0; k < stages_.size(); ++k) {
    const StageInfo& s = stages_[k];
    if (static_cast<int>(s.dynamics_rows.size()) != s.nx_next)
      fail(static_cast<int>(k), std::to_string(s.dynamics_rows.size()) + " dynamics rows for " +
                                    std::to_string(s.nx_next) + " states of the next stage");
    hits[k].assign(s.dynamics_rows.size(), 0);
  }
  for (const Placed& pl : placed_) {
    const auto& in = p_->instances_[static_cast<std::size_t>(pl.instance)];
    const auto& blk = p_->blocks_[static_cast<std::size_t>(in.block)];
    const StageInfo& s = stages_[static_cast<std::size_t>(pl.stage)];
    auto is_next = [&](int local) {
      const int c = pl.col[static_cast<std::size_t>(local)];
      return c >= s.col_next() && c < s.col_p();
    };
    for (std::size_t n = 0; n < blk.jac_row.size(); ++n) {
      if (!is_next(blk.jac_col[n])) continue;
      const int pos = pl.row_pos + blk.jac_row[n];
      if (!pl.dynamics || pl.col[static_cast<std::size_t>(blk.jac_col[n])] - s.col_next() != pos)
        fail(pl.stage, "row " + std::to_string(in.row0 + blk.jac_row[n]) + " of '" + blk.family +
                           "' reads x_{k+1} off the diagonal");
      ++hits[static_cast<std::size_t>(pl.stage)][static_cast<std::size_t>(pos)];
    }
    for (std::size_t n = 0; n < blk.hess_row.size(); ++n)
      if (is_next(blk.hess_row[n]) || is_next(blk.hess_col[n]))
        fail(pl.stage, "'" + blk.family + "' has second derivatives in x_{k+1}");
  }
  for (std::size_t k = 0; k < hits.size(); ++k)
    for (int h : hits[k])
      if (h != 1) fail(static_cast<int>(k), "a dynamics row does not read its entry of x_{k+1}");
}

void StagedView::check_sizes(const std::vector<StageBlocks>& blocks) const {
  if (blocks.size() != stages_.size())
    throw std::invalid_argument("nlp::StageStructure: " + std::to_string(blocks.size()) +
                                " blocks for " + std::to_string(stages_.size()) +
                                " stages (use make_blocks())");
}

// The stages split into contiguous chunks, taken by the threads in turn: an instance writes only
// into its own stage's blocks, and each stage's sums keep the serial order of placed_.
bool StagedView::eval_values(std::span<const double> x, std::vector<StageBlocks>& blocks) {
  p_->check_finalized("stage_structure()->eval_values");
  check_sizes(blocks);
  p_->parallel(StagedProblem::Job::stage_values, n_stages(), [&](int t, int begin, int end) {
    StagedProblem::Scratch& sc = p_->scratch_[static_cast<std::size_t>(t)];
    for (int k = begin; k < end; ++k) blocks[static_cast<std::size_t>(k)].cost = 0;
    for (const Placed& pl : placed_) {
      if (pl.stage < begin || pl.stage >= end) continue;
      const auto& in = p_->instances_[static_cast<std::size_t>(pl.instance)];
      const auto& blk = p_->blocks_[static_cast<std::size_t>(in.block)];
      StageBlocks& b = blocks[static_cast<std::size_t>(pl.stage)];
      if (blk.has_cost) b.cost += *p_->eval_instance(in, StagedProblem::Part::cost, x, sc);
      if (blk.ng > 0)
        p_->eval_instance(in, StagedProblem::Part::rows, x, sc,
                          (pl.dynamics ? b.dynamics : b.g).data() + pl.row_pos);
    }
  });
  return std::all_of(blocks.begin(), blocks.end(),
                     [](const StageBlocks& b) { return finite(b, true, false); });
}

bool StagedView::eval_jacobians(std::span<const double> x, std::vector<StageBlocks>& blocks) {
  p_->check_finalized("stage_structure()->eval_jacobians");
  check_sizes(blocks);
  p_->parallel(StagedProblem::Job::stage_jacobians, n_stages(), [&](int t, int begin, int end) {
    StagedProblem::Scratch& sc = p_->scratch_[static_cast<std::size_t>(t)];
    for (int k = begin; k < end; ++k) {
      StageBlocks& b = blocks[static_cast<std::size_t>(k)];
      b.dynamics_jacobian.setZero();
      b.g_jacobian.setZero();
      b.gradient.setZero();
    }
    for (const Placed& pl : placed_) {
      if (pl.stage < begin || pl.stage >= end) continue;
      const auto& in = p_->instances_[static_cast<std::size_t>(pl.instance)];
      const auto& blk = p_->blocks_[static_cast<std::size_t>(in.block)];
      StageBlocks& b = blocks[static_cast<std::size_t>(pl.stage)];
      if (blk.has_cost) {
        const double* v = p_->eval_instance(in, StagedProblem::Part::gradient, x, sc);
        for (std::size_t n = 0; n < blk.grad_col.size(); ++n)
          b.gradient[pl.col[static_cast<std::size_t>(blk.grad_col[n])]] += v[n];
      }
      if (blk.ng > 0) {
        Eigen::MatrixXd& J = pl.dynamics ? b.dynamics_jacobian : b.g_jacobian;
        const double* v = p_->eval_instance(in, StagedProblem::Part::jacobian, x, sc);
        for (std::size_t n = 0; n < blk.jac_row.size(); ++n)
          J(pl.row_pos + blk.jac_row[n], pl.col[static_cast<std::size_t>(blk.jac_col[n])]) += v[n];
      }
    }
  });
  return std::all_of(blocks.begin(), blocks.end(),
                     [](const StageBlocks& b) { return finite(b, false, true); });
}

bool StagedView::eval_hessians(std::span<const double> x, double sigma,
                               std::span<const double> lambda, std::vector<StageBlocks>& blocks) {
  p_->check_finalized("stage_structure()->eval_hessians");
  check_sizes(blocks);
  if (!p_->has_hessian_) return false;
  // A buffer of the calling thread's (this runs at every iteration and must not allocate), by a
  // reference that the lambda captures: named directly inside the lambda, a thread_local would
  // be each worker's own, empty vector.
  thread_local std::vector<char> buffer;
  std::vector<char>& stage_ok = buffer;
  stage_ok.assign(stages_.size(), 1);
  p_->parallel(StagedProblem::Job::stage_hessians, n_stages(), [&](int t, int begin, int end) {
    StagedProblem::Scratch& sc = p_->scratch_[static_cast<std::size_t>(t)];
    for (int k = begin; k < end; ++k)
      for_each_hessian_block(k, blocks, [](auto&& H) { H.setZero(); });
    for (const Placed& pl : placed_) {
      if (pl.stage < begin || pl.stage >= end) continue;
      const auto& in = p_->instances_[static_cast<std::size_t>(pl.instance)];
      const auto& blk = p_->blocks_[static_cast<std::size_t>(in.block)];
      if (blk.hess_row.empty()) continue;
      Eigen::MatrixXd& H = blocks[static_cast<std::size_t>(pl.stage)].hessian;
      const double* v = p_->eval_instance(in, StagedProblem::Part::hessian, x, sc, nullptr, sigma,
                                          in.row0 >= 0 ? lambda.data() + in.row0 : nullptr);
      for (std::size_t n = 0; n < blk.hess_row.size(); ++n) {
        const int a = pl.col[static_cast<std::size_t>(blk.hess_row[n])];
        const int c = pl.col[static_cast<std::size_t>(blk.hess_col[n])];
        H(a, c) += v[n];
        if (blk.hess_row[n] != blk.hess_col[n]) H(c, a) += v[n];
      }
    }
    for (int k = begin; k < end; ++k)
      for_each_hessian_block(k, blocks, [&](auto&& H) {
        if (!H.allFinite()) stage_ok[static_cast<std::size_t>(k)] = 0;
      });
  });
  return std::all_of(stage_ok.begin(), stage_ok.end(), [](char c) { return c != 0; });
}

}  // namespace belay::nlp
