#include "belay/stageqp/dense.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "shape.hpp"

namespace belay::stageqp {

DenseKktSolver::DenseKktSolver(const StageQp& shape, DenseOptions options)
    : opt_(options), np_(shape.np()) {
  if (!(opt_.zero_tol >= 0) || !(opt_.rank_tol >= 0))
    throw std::invalid_argument("DenseKktSolver: zero_tol and rank_tol must be >= 0");
  const int K1 = shape.n_stages();
  dims_.resize(static_cast<std::size_t>(K1));
  x_off_.resize(static_cast<std::size_t>(K1));
  u_off_.resize(static_cast<std::size_t>(K1));
  g_off_.resize(static_cast<std::size_t>(K1));
  dyn_off_.resize(static_cast<std::size_t>(K1));
  int col = 0;
  for (int k = 0; k < K1; ++k) {
    const auto i = static_cast<std::size_t>(k);
    dims_[i] = shape.dims(k);
    x_off_[i] = col;
    u_off_[i] = col + dims_[i].nx;
    col += dims_[i].nx + dims_[i].nu;
  }
  n_ = col + np_;
  int row = n_;
  for (int k = 0; k < K1; ++k) {
    const auto i = static_cast<std::size_t>(k);
    g_off_[i] = row;
    row += dims_[i].ng;
    dyn_off_[i] = row;
    if (k + 1 < K1) row += dims_[i + 1].nx;
  }
  m_ = row - n_;
  const int N = n_ + m_;
  kkt_ = Eigen::MatrixXd::Zero(N, N);
  scaled_ = Eigen::MatrixXd::Zero(N, N);
  scale_ = Eigen::VectorXd::Ones(N);
  jt_ = Eigen::MatrixXd::Zero(n_, m_);
  rhs_ = Eigen::VectorXd::Zero(N);
  sol_ = Eigen::VectorXd::Zero(N);
  eig_.emplace(N);
  qr_ = Eigen::ColPivHouseholderQR<Eigen::MatrixXd>(n_, m_);
}

FactorInfo DenseKktSolver::factor(const StageQp& qp) {
  detail::check_shape("DenseKktSolver::factor", qp, dims_, np_);
  factored_ = false;
  kkt_.setZero();
  const int K1 = static_cast<int>(dims_.size());
  const int p_off = n_ - np_;
  for (int k = 0; k < K1; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const StageDims& d = dims_[i];
    const QpStage& s = qp[k];
    // Column of entry j of w_k = [x_k; u_k; p] in the KKT ordering.
    auto idx = [&](int j) {
      if (j < d.nx) return x_off_[i] + j;
      if (j < d.nx + d.nu) return u_off_[i] + j - d.nx;
      return p_off + j - d.nx - d.nu;
    };
    const int nw = d.nx + d.nu + np_;
    for (int a = 0; a < nw; ++a)
      for (int b = 0; b < nw; ++b) kkt_(idx(a), idx(b)) += s.H(a, b);
    for (int r = 0; r < d.ng; ++r)
      for (int b = 0; b < nw; ++b) kkt_(g_off_[i] + r, idx(b)) = s.G(r, b);
    if (k + 1 < K1) {
      const int nx1 = dims_[i + 1].nx;
      const int r0 = dyn_off_[i];
      kkt_.block(r0, x_off_[i], nx1, d.nx) = s.A;
      kkt_.block(r0, u_off_[i], nx1, d.nu) = s.B;
      kkt_.block(r0, p_off, nx1, np_) = s.P;
      kkt_.block(r0, x_off_[i + 1], nx1, nx1).diagonal().setConstant(-1.0);
    }
  }
  kkt_.topRightCorner(n_, m_) = kkt_.bottomLeftCorner(m_, n_).transpose();
  // Equilibrate (Ruiz): D K D with every row's largest entry near 1, D_i <- D_i / sqrt(row max)
  // a few times. The inertia does not change (Sylvester) and the tolerances below become
  // independent of the rows' and variables' scales.
  // Start from the rows of J divided by their largest entry: symmetric Ruiz alone can settle on
  // scaling a variable down instead of a huge row (then H's entries there look like zeros).
  scale_.setOnes();
  for (int i = n_; i < n_ + m_; ++i) {
    const double r = n_ > 0 ? kkt_.row(i).head(n_).cwiseAbs().maxCoeff() : 0.0;
    if (r > 0 && std::isfinite(r)) scale_(i) = 1.0 / r;
  }
  scaled_ = scale_.asDiagonal() * kkt_ * scale_.asDiagonal();
  for (int it = 0; it < 20; ++it) {
    double worst = 0;
    for (int i = 0; i < n_ + m_; ++i) {
      const double r = scaled_.row(i).cwiseAbs().maxCoeff();
      if (r > 0 && std::isfinite(r)) {
        scale_(i) /= std::sqrt(r);
        worst = std::max(worst, std::abs(1.0 - r));
      }
    }
    scaled_ = scale_.asDiagonal() * kkt_ * scale_.asDiagonal();
    if (worst < 1e-2) break;
  }
  jt_ = scaled_.bottomLeftCorner(m_, n_).transpose();

  FactorInfo info;
  row_rank_ = m_;
  inertia_ = {};
  if (n_ + m_ == 0) {  // nothing to factor (Eigen's eigensolver refuses an empty matrix)
    factored_ = true;
    return info;
  }
  if (m_ > 0) {
    qr_.setThreshold(opt_.rank_tol);
    qr_.compute(jt_);
    row_rank_ = static_cast<int>(qr_.rank());
  }
  eig_->compute(scaled_);
  const Eigen::VectorXd& ev = eig_->eigenvalues();
  const double scale = ev.size() > 0 ? ev.cwiseAbs().maxCoeff() : 0.0;
  inertia_ = {};
  for (Eigen::Index j = 0; j < ev.size(); ++j) {
    if (std::abs(ev(j)) <= opt_.zero_tol * scale || !std::isfinite(ev(j)))
      ++inertia_.zero;
    else if (ev(j) > 0)
      ++inertia_.positive;
    else
      ++inertia_.negative;
  }
  const std::string counts = " (inertia " + std::to_string(inertia_.positive) + " positive, " +
                             std::to_string(inertia_.negative) + " negative, " +
                             std::to_string(inertia_.zero) + " zero; want " + std::to_string(n_) +
                             ", " + std::to_string(m_) + ", 0)";
  if (row_rank_ < m_) {
    info.inertia = Inertia::rank_deficient;
    notes_ = "dense: the rows have rank " + std::to_string(row_rank_) + " < " + std::to_string(m_) +
             counts;
    info.notes = notes_;
  } else if (inertia_.positive != n_ || inertia_.negative != m_ || inertia_.zero != 0) {
    info.inertia = Inertia::not_positive_definite;
    notes_ = "dense: H is not positive definite on the rows' null space" + counts;
    info.notes = notes_;
  } else {
    factored_ = true;
  }
  return info;
}

void DenseKktSolver::solve(const StageQp& qp, QpSolution& out) {
  detail::check_shape("DenseKktSolver::solve", qp, dims_, np_);
  detail::check_solution("DenseKktSolver::solve", qp, out);
  if (!factored_)
    throw std::logic_error("DenseKktSolver::solve: the last factor() was not `correct`");
  const int K1 = static_cast<int>(dims_.size());
  const int p_off = n_ - np_;
  rhs_.setZero();
  for (int k = 0; k < K1; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const StageDims& d = dims_[i];
    const QpStage& s = qp[k];
    rhs_.segment(x_off_[i], d.nx) -= s.h.head(d.nx);
    rhs_.segment(u_off_[i], d.nu) -= s.h.segment(d.nx, d.nu);
    rhs_.segment(p_off, np_) -= s.h.tail(np_);
    rhs_.segment(g_off_[i], d.ng) = -s.g;
    if (k + 1 < K1) rhs_.segment(dyn_off_[i], dims_[i + 1].nx) = -s.b;
  }
  if (n_ + m_ == 0) return;  // an empty problem: out holds empty vectors
  // K^-1 = D (D K D)^-1 D, (D K D)^-1 = V diag(1/ev) V'.
  rhs_.array() *= scale_.array();
  sol_.noalias() = eig_->eigenvectors().transpose() * rhs_;
  sol_.array() /= eig_->eigenvalues().array();
  rhs_.noalias() = eig_->eigenvectors() * sol_;
  rhs_.array() *= scale_.array();
  for (int k = 0; k < K1; ++k) {
    const auto i = static_cast<std::size_t>(k);
    const StageDims& d = dims_[i];
    out.x[i] = rhs_.segment(x_off_[i], d.nx);
    out.u[i] = rhs_.segment(u_off_[i], d.nu);
    out.nu[i] = rhs_.segment(g_off_[i], d.ng);
    if (k + 1 < K1) out.lambda[i] = rhs_.segment(dyn_off_[i], dims_[i + 1].nx);
  }
  out.p = rhs_.segment(p_off, np_);
}

}  // namespace belay::stageqp
