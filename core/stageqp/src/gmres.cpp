#include "belay/stageqp/gmres.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>

#include "shape.hpp"

namespace belay::stageqp {

void GmresRefiner::set_threads(StageThreads* threads) {
  threads_ = threads;
  if (threads_) reserve_scratch(work_, threads_);
}

namespace {
// A right-hand side's pieces in the flattened order, p's rows left out: h over x_k and u_k, b_k
// and g_k per stage.
template <class Qp, class F>
void each_piece(Qp& q, F&& f) {
  for (int k = 0; k < q.n_stages(); ++k) {
    const StageDims& d = q.dims(k);
    f(q[k].h.head(d.nx + d.nu));
    f(q[k].b);
    f(q[k].g);
  }
}
}  // namespace

GmresRefiner::GmresRefiner(const StageQp& shape, int restart)
    : restart_(restart),
      n_(shape.n_var() + shape.n_row()),
      work_(shape.all_dims(), shape.np()),
      scale_(shape),
      z_sol_(make_solution(shape)),
      best_(z_sol_),
      V_(Eigen::MatrixXd::Zero(n_, restart + 1)),
      Z_(Eigen::MatrixXd::Zero(n_, restart)),
      H_(Eigen::MatrixXd::Zero(restart + 1, restart)),
      cs_(Eigen::VectorXd::Zero(restart)),
      sn_(Eigen::VectorXd::Zero(restart)),
      g_(Eigen::VectorXd::Zero(restart + 1)),
      y_(Eigen::VectorXd::Zero(restart)),
      w_(Eigen::VectorXd::Zero(n_)) {
  if (restart < 1)
    throw std::invalid_argument("GmresRefiner: restart = " + std::to_string(restart) +
                                " (need at least 1)");
}

void GmresRefiner::pack_rhs(const StageQp& from, Eigen::Ref<Eigen::VectorXd> to) const {
  const int np = from.np();
  Eigen::Index at = 0;
  each_piece(from, [&](const auto& v) {
    to.segment(at, v.size()) = v;
    at += v.size();
  });
  auto p = to.segment(at, np);
  p.setZero();
  for (int k = 0; k < from.n_stages(); ++k) p += from[k].h.tail(np);
}

void GmresRefiner::unpack_rhs(const Eigen::Ref<const Eigen::VectorXd>& from, StageQp& to) const {
  const int np = to.np();
  Eigen::Index at = 0;
  each_piece(to, [&](auto&& v) {
    v = from.segment(at, v.size());
    at += v.size();
  });
  for (int k = 1; k < to.n_stages(); ++k) to[k].h.tail(np).setZero();
  to[0].h.tail(np) = from.segment(at, np);
}

void GmresRefiner::pack_solution(const QpSolution& from, Eigen::Ref<Eigen::VectorXd> to) const {
  Eigen::Index at = 0;
  detail::each_solution_vector(from, [&](const Eigen::VectorXd& v) {
    to.segment(at, v.size()) = v;
    at += v.size();
  });
}

int GmresRefiner::cycle(const StageQp& qp, KktSolver& kkt, QpSolution& s, double tol,
                        double reduction, int budget) {
  // work_ holds r = K s + rhs; the cycle solves K c = -r for the correction c.
  pack_rhs(work_, w_);
  const double beta = w_.norm();
  if (!(beta > 0) || !std::isfinite(beta)) return 0;
  tol = std::max(tol, reduction * beta);
  V_.col(0) = -w_ / beta;
  g_.setZero();
  g_(0) = beta;
  int j = 0, solves = 0;
  while (j < restart_ && solves < budget) {
    // z_j = M^-1 v_j: the factorization's solve gives y with K y + rhs = 0, so rhs = -v_j.
    w_ = -V_.col(j);
    unpack_rhs(w_, work_);
    kkt.solve(work_, z_sol_);
    ++solves;
    pack_solution(z_sol_, Z_.col(j));
    kkt_product(qp, z_sol_, work_, threads_);
    pack_rhs(work_, w_);
    // Modified Gram-Schmidt, twice: K's condition makes one pass lose orthogonality.
    H_.col(j).setZero();
    for (int pass = 0; pass < 2; ++pass)
      for (int i = 0; i <= j; ++i) {
        const double hij = V_.col(i).dot(w_);
        H_(i, j) += hij;
        w_ -= hij * V_.col(i);
      }
    const double h = w_.norm();
    if (!std::isfinite(h)) break;  // a NaN from the solve: this column is not used
    H_(j + 1, j) = h;
    if (h > 0) V_.col(j + 1) = w_ / h;
    for (int i = 0; i < j; ++i) {
      const double a = H_(i, j), b = H_(i + 1, j);
      H_(i, j) = cs_(i) * a + sn_(i) * b;
      H_(i + 1, j) = -sn_(i) * a + cs_(i) * b;
    }
    const double den = std::hypot(H_(j, j), H_(j + 1, j));
    if (!(den > 0)) break;  // K M^-1 singular on the Krylov space: no use for this column
    cs_(j) = H_(j, j) / den;
    sn_(j) = H_(j + 1, j) / den;
    H_(j, j) = den;
    H_(j + 1, j) = 0;
    g_(j + 1) = -sn_(j) * g_(j);
    g_(j) = cs_(j) * g_(j);
    ++j;
    // |g_j| is the 2-norm of the residual the cycle's correction would leave (in exact
    // arithmetic), at least its largest entry.
    if (std::abs(g_(j)) <= tol || h == 0) break;
  }
  if (j == 0) return solves;
  auto y = y_.head(j);
  y = g_.head(j);
  H_.topLeftCorner(j, j).triangularView<Eigen::Upper>().solveInPlace(y);
  w_.noalias() = Z_.leftCols(j) * y;
  if (!w_.allFinite()) return solves;
  // s += c.
  Eigen::Index at = 0;
  detail::each_solution_vector(s, [&](Eigen::VectorXd& v) {
    v += w_.segment(at, v.size());
    at += v.size();
  });
  return solves;
}

GmresRefiner::Outcome GmresRefiner::refine(const StageQp& qp, KktSolver& kkt, QpSolution& s,
                                           double tol, int max_solves, double backward_tol,
                                           bool same_matrix) {
  if (qp.n_var() + qp.n_row() != n_ || qp.n_stages() != work_.n_stages())
    throw std::invalid_argument("GmresRefiner::refine: the QP's shape is not the refiner's");
  Outcome out;
  const bool test = backward_tol > 0;
  // The residual in work_, and its backward error against the denominators |K| |s| + |rhs| of
  // an earlier s: they move by about the corrections' relative size, which is about the
  // backward error's. Recomputed only after a cycle that started above 1e-6 (a solve far from
  // K's: a rank decision, a nearby matrix's factorization).
  // With new denominators the residual and they come from one pass over the stages
  // (kkt_residual_backward: a stage's matrices are still in the cache for the second use).
  auto residual = [&](bool new_scale, bool same) {
    if (test && new_scale) {
      out.backward = kkt_residual_backward(qp, s, work_, scale_, same, threads_);
    } else {
      kkt_residual_rhs(qp, s, work_, threads_);
      if (test) out.backward = backward_error(work_, scale_);
    }
    return max_abs_rhs(work_);
  };
  out.initial = out.residual = residual(true, same_matrix);
  out.initial_backward = out.backward;
  if (!(out.residual > tol)) return out;  // (a NaN residual is not refined either)
  if (test && out.backward <= backward_tol) return out;
  best_ = s;
  double best_backward = out.backward;
  while (out.solves < max_solves) {
    // With a backward tolerance, the cycle's aim: the 2-norm reduced by what the backward
    // error still lacks (it scales with the residual where |K| |s| + |rhs| does not change).
    const double reduction =
        backward_tol > 0 && out.backward > 0 ? std::min(1.0, backward_tol / out.backward) : 0;
    const int made = cycle(qp, kkt, s, tol, reduction, max_solves - out.solves);
    out.solves += made;
    const double res = residual(out.backward > 1e-6, true);
    // Progress is measured by what the refinement aims at. With the backward test that is the
    // backward error, not the largest residual: where rows of very different scales meet, the
    // largest residual is that of the large rows' round-off, which a correction moves up or down
    // by a few ulps while it reduces the small rows' error by orders of magnitude.
    const bool progress = test ? out.backward < best_backward : res < out.residual;
    if (!progress) {  // no progress (round-off's floor): keep the best iterate
      s = best_;
      out.backward = best_backward;
      break;
    }
    out.residual = res;
    best_ = s;
    best_backward = out.backward;
    if (res <= tol || made == 0 || (test && out.backward <= backward_tol)) break;
  }
  return out;
}

}  // namespace belay::stageqp
