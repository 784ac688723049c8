#include "belay/nlp/control_fit.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "belay/nlp/problem.hpp"
#include "belay/nlp/stage_structure.hpp"

namespace belay::nlp {
namespace {

// v moved into [lo, hi] (std::clamp needs lo <= hi; inconsistent bounds are the solver's to
// report, not a reason for undefined behaviour here).
double clip(double v, double lo, double hi) {
  return std::min(std::max(v, lo), hi);
}

// How far v lies outside [lo, hi].
double miss(double v, double lo, double hi) {
  if (v < lo) return v - lo;
  if (v > hi) return v - hi;
  return 0.0;
}

// One stage's least-squares problem: the columns of v_k that may move and the LM state.
struct StageFit {
  int stage = 0;
  std::vector<int> cols;  // columns of v_k (inside u_k) that move
  std::vector<int> vars;  // their global variables
  double lambda = 1e-6;   // LM damping, relative to the largest diagonal of J^T J
  double sum = 0;         // the current sum of squares
  bool done = false;
  int iterations = 0;
  Eigen::VectorXd saved;  // u before the trial step
};

// The misses of stage k's rows (dynamics, then stage rows) at the values in b.
void stage_misses(const StageInfo& s, const StageBlocks& b, const std::vector<double>& g_lb,
                  const std::vector<double>& g_ub, Eigen::VectorXd& r) {
  const int nd = static_cast<int>(s.dynamics_rows.size());
  const int ng = static_cast<int>(s.rows.size());
  r.resize(nd + ng);
  for (int i = 0; i < nd; ++i) {
    const auto row = static_cast<std::size_t>(s.dynamics_rows[static_cast<std::size_t>(i)]);
    r[i] = miss(b.dynamics[i], g_lb[row], g_ub[row]);
  }
  for (int i = 0; i < ng; ++i) {
    const auto row = static_cast<std::size_t>(s.rows[static_cast<std::size_t>(i)]);
    r[nd + i] = miss(b.g[i], g_lb[row], g_ub[row]);
  }
}

bool finite(const StageBlocks& b) {
  return b.dynamics.allFinite() && b.g.allFinite();
}

}  // namespace

ControlFitReport fit_controls(Problem& problem, std::span<double> x,
                              std::span<const unsigned char> movable,
                              const ControlFitOptions& options) {
  const int n = problem.n_var(), m = problem.n_con();
  if (static_cast<int>(x.size()) != n || static_cast<int>(movable.size()) != n)
    throw std::invalid_argument("fit_controls: x and movable need " + std::to_string(n) +
                                " entries, have " + std::to_string(x.size()) + " and " +
                                std::to_string(movable.size()));
  StageStructure* st = problem.stage_structure();
  if (!st)
    throw std::invalid_argument("fitting the guess's controls needs a stage structure: " +
                                problem.stage_structure_error());
  std::vector<double> x_lb(static_cast<std::size_t>(n)), x_ub(x_lb),
      g_lb(static_cast<std::size_t>(m)), g_ub(g_lb);
  problem.bounds(x_lb, x_ub, g_lb, g_ub);
  if (!(options.margin >= 0 && options.margin < 0.5))
    throw std::invalid_argument("fit_controls: the margin must be in [0, 0.5)");
  // The bounds the fit aims at: the inequality rows' tightened by the margin.
  std::vector<double> t_lb = g_lb, t_ub = g_ub;
  for (std::size_t i = 0; i < g_lb.size(); ++i) {
    const double lo = g_lb[i], hi = g_ub[i];
    if (!(lo < hi) || options.margin == 0) continue;
    if (std::isfinite(lo) && std::isfinite(hi)) {
      t_lb[i] = lo + options.margin * (hi - lo);
      t_ub[i] = hi - options.margin * (hi - lo);
    } else if (std::isfinite(lo)) {
      t_lb[i] = lo + options.margin * std::max(1.0, std::abs(lo));
    } else if (std::isfinite(hi)) {
      t_ub[i] = hi - options.margin * std::max(1.0, std::abs(hi));
    }
  }

  const int K = st->n_stages();
  std::vector<StageBlocks> blocks = st->make_blocks();
  std::vector<StageFit> fits;
  for (int k = 0; k < K; ++k) {
    const StageInfo& s = st->stage(k);
    StageFit f;
    f.stage = k;
    for (int j = 0; j < s.u.size; ++j)
      if (movable[static_cast<std::size_t>(s.u.offset + j)]) {
        f.cols.push_back(s.col_u() + j);
        f.vars.push_back(s.u.offset + j);
      }
    if (!f.cols.empty()) fits.push_back(std::move(f));
  }

  ControlFitReport report;
  report.stages = static_cast<int>(fits.size());
  // Sums of squares and the largest miss over every stage, at the values in `blocks`.
  Eigen::VectorXd r;
  auto totals = [&](double& max_miss, double& sum) {
    max_miss = 0;
    sum = 0;
    for (int k = 0; k < K; ++k) {
      stage_misses(st->stage(k), blocks[static_cast<std::size_t>(k)], g_lb, g_ub, r);
      if (r.size() == 0) continue;
      max_miss = std::max(max_miss, r.cwiseAbs().maxCoeff());
      sum += r.squaredNorm();
    }
  };

  // The rows' values at x into blocks; true if all are finite (a non-finite cost does not
  // matter to the fit, although eval_values reports it).
  auto eval_rows = [&] {
    st->eval_values(x, blocks);
    ++report.evaluations;
    return std::all_of(blocks.begin(), blocks.end(),
                       [](const StageBlocks& b) { return finite(b); });
  };

  // The boxes first: a guess outside them is clipped, as every solver would.
  for (const StageFit& f : fits)
    for (int v : f.vars) {
      const auto j = static_cast<std::size_t>(v);
      x[j] = clip(x[j], x_lb[j], x_ub[j]);
    }
  if (!eval_rows()) {
    for (int k = 0; k < K; ++k)
      if (!finite(blocks[static_cast<std::size_t>(k)]))
        throw std::invalid_argument("fit_controls: the guess gives a non-finite row at stage " +
                                    std::to_string(k));
  }
  totals(report.max_miss_before, report.sum_squares_before);
  for (StageFit& f : fits) {
    stage_misses(st->stage(f.stage), blocks[static_cast<std::size_t>(f.stage)], t_lb, t_ub, r);
    f.sum = r.squaredNorm();
    f.done = f.sum == 0;
  }

  Eigen::MatrixXd J, H;
  Eigen::VectorXd du, rhs;
  bool values_current = true;  // blocks hold the values at x (not a rejected trial's)
  for (int it = 0; it < options.max_iterations; ++it) {
    if (std::all_of(fits.begin(), fits.end(), [](const StageFit& f) { return f.done; })) break;
    // Linearize every stage still moving at the current point (its values are finite: it was
    // accepted; a stage whose Jacobian is not stops where it is).
    if (!values_current && !eval_rows())
      throw std::logic_error("fit_controls: an accepted point is no longer finite");
    st->eval_jacobians(x, blocks);
    ++report.evaluations;
    for (StageFit& f : fits) {
      if (f.done) continue;
      const StageInfo& s = st->stage(f.stage);
      const StageBlocks& b = blocks[static_cast<std::size_t>(f.stage)];
      if (!b.dynamics_jacobian.allFinite() || !b.g_jacobian.allFinite()) {
        f.done = true;
        continue;
      }
      stage_misses(s, b, t_lb, t_ub, r);
      const int nd = static_cast<int>(s.dynamics_rows.size());
      const int nc = static_cast<int>(f.cols.size());
      J.setZero(r.size(), nc);
      // A row inside its bounds does not pull (its miss is zero and so is its linearization's
      // contribution: the hinge is linearized on the side the row is on).
      for (int i = 0; i < r.size(); ++i) {
        if (r[i] == 0) {
          const int row = i < nd ? s.dynamics_rows[static_cast<std::size_t>(i)]
                                 : s.rows[static_cast<std::size_t>(i - nd)];
          if (t_lb[static_cast<std::size_t>(row)] != t_ub[static_cast<std::size_t>(row)]) continue;
        }
        const Eigen::MatrixXd& Jb = i < nd ? b.dynamics_jacobian : b.g_jacobian;
        const int bi = i < nd ? i : i - nd;
        for (int c = 0; c < nc; ++c) J(i, c) = Jb(bi, f.cols[static_cast<std::size_t>(c)]);
      }
      rhs.noalias() = -J.transpose() * r;
      // A variable on its box whose descent direction points out of it stays there, and the
      // step is computed for the others (a projected step alone would keep moving them as if
      // it could still move).
      for (int c = 0; c < nc; ++c) {
        const auto j = static_cast<std::size_t>(f.vars[static_cast<std::size_t>(c)]);
        if ((x[j] <= x_lb[j] && rhs[c] < 0) || (x[j] >= x_ub[j] && rhs[c] > 0)) {
          J.col(c).setZero();
          rhs[c] = 0;
        }
      }
      H.noalias() = J.transpose() * J;
      const double scale = std::max(H.diagonal().maxCoeff(), 1e-300);
      f.saved.resize(nc);
      for (int c = 0; c < nc; ++c) f.saved[c] = x[static_cast<std::size_t>(f.vars[c])];
      H.diagonal().array() += f.lambda * scale;
      du = H.ldlt().solve(rhs);
      for (int c = 0; c < nc; ++c) {
        const auto j = static_cast<std::size_t>(f.vars[static_cast<std::size_t>(c)]);
        x[j] = clip(f.saved[c] + du[c], x_lb[j], x_ub[j]);
      }
    }
    // The trial point: each stage keeps its step only if its own sum fell.
    eval_rows();  // a stage with a non-finite row rejects its step below
    values_current = true;
    for (StageFit& f : fits) {
      if (f.done) continue;
      ++f.iterations;
      const StageBlocks& b = blocks[static_cast<std::size_t>(f.stage)];
      double sum = std::numeric_limits<double>::infinity();
      if (finite(b)) {
        stage_misses(st->stage(f.stage), b, t_lb, t_ub, r);
        sum = r.squaredNorm();
      }
      if (sum < f.sum) {
        f.done = f.sum - sum <= options.relative_decrease * f.sum || sum == 0;
        f.sum = sum;
        f.lambda = std::max(f.lambda / 10, 1e-12);
      } else {
        values_current = false;
        for (std::size_t c = 0; c < f.vars.size(); ++c)
          x[static_cast<std::size_t>(f.vars[c])] = f.saved[static_cast<Eigen::Index>(c)];
        f.lambda *= 10;
        f.done = f.lambda > 1e8;  // no step along the gradient lowers the sum any more
      }
    }
  }
  for (const StageFit& f : fits) report.iterations = std::max(report.iterations, f.iterations);
  if (!values_current && !eval_rows())
    throw std::logic_error("fit_controls: the fitted point is not finite");
  totals(report.max_miss_after, report.sum_squares_after);
  return report;
}

}  // namespace belay::nlp
