// Shared helpers for the core/sym tests: tolerant comparison, dense views of
// sparse outputs, and central finite differences of compiled Functions.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "belay/sym/function.hpp"

namespace symtest {

using Vec = std::vector<double>;
using belay::sym::Function;
using belay::sym::Sparsity;

// |a - b| <= rtol * max(1, |a|, |b|): relative for large values, absolute near zero.
inline bool close(double a, double b, double rtol = 1e-6) {
  if (std::isnan(a) || std::isnan(b)) return false;
  return std::abs(a - b) <= rtol * std::max({1.0, std::abs(a), std::abs(b)});
}

// Uniform random vector in [lo, hi].
inline Vec random_vec(std::mt19937& rng, int n, double lo = -1.5, double hi = 1.5) {
  std::uniform_real_distribution<double> u(lo, hi);
  Vec v(static_cast<std::size_t>(n));
  for (auto& e : v) e = u(rng);
  return v;
}

// Dense rows x cols matrix from CCS nonzeros.
inline Eigen::MatrixXd to_dense(const Sparsity& sp, const Vec& nz) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(sp.rows(), sp.cols());
  for (int c = 0; c < sp.cols(); ++c)
    for (int k = sp.colind()[static_cast<std::size_t>(c)];
         k < sp.colind()[static_cast<std::size_t>(c) + 1]; ++k)
      m(sp.row()[static_cast<std::size_t>(k)], c) = nz.at(static_cast<std::size_t>(k));
  return m;
}

// Column-major full vector (numel entries, structural zeros as 0) from CCS nonzeros.
inline Vec to_full(const Sparsity& sp, const Vec& nz) {
  Eigen::MatrixXd m = to_dense(sp, nz);
  return Vec(m.data(), m.data() + m.size());
}

// Result of a finite-difference Jacobian: the Richardson-extrapolated value
// and whether the two step sizes agreed (false near a kink or a jump, where
// finite differences say nothing about the derivative).
struct FdJacobian {
  Eigen::MatrixXd J;
  bool reliable = true;
};

// Central differences of F: R^n -> R^m at x, with steps h and h/2,
// combined by Richardson extrapolation (error O(h^4)).
inline FdJacobian fd_jacobian(const std::function<Vec(const Vec&)>& F, const Vec& x,
                              double h = 1e-5) {
  const Vec f0 = F(x);
  const int m = static_cast<int>(f0.size());
  const int n = static_cast<int>(x.size());
  FdJacobian r;
  r.J.resize(m, n);
  for (int j = 0; j < n; ++j) {
    auto central = [&](double step) {
      Vec xp = x, xm = x;
      xp[static_cast<std::size_t>(j)] += step;
      xm[static_cast<std::size_t>(j)] -= step;
      const Vec fp = F(xp), fm = F(xm);
      Eigen::VectorXd d(m);
      for (int i = 0; i < m; ++i)
        d(i) = (fp[static_cast<std::size_t>(i)] - fm[static_cast<std::size_t>(i)]) / (2 * step);
      return d;
    };
    const Eigen::VectorXd d1 = central(h), d2 = central(h / 2);
    for (int i = 0; i < m; ++i) {
      r.J(i, j) = (4 * d2(i) - d1(i)) / 3;
      if (!close(d1(i), d2(i), 1e-7)) r.reliable = false;
    }
  }
  return r;
}

// Full (column-major, structural zeros included) value of output `out` of f
// as a function of input `in`, the other inputs fixed at args.
inline std::function<Vec(const Vec&)> as_map(const Function& f, int out, int in,
                                             std::vector<Vec> args) {
  return [f, out, in, args](const Vec& x) {
    std::vector<Vec> a = args;
    a[static_cast<std::size_t>(in)] = x;
    const auto res = f(a);
    return to_full(f.sparsity_out(out), res[static_cast<std::size_t>(out)]);
  };
}

// Dense value of output `out` of f at args.
inline Eigen::MatrixXd eval_dense(const Function& f, int out, const std::vector<Vec>& args) {
  const auto res = f(args);
  return to_dense(f.sparsity_out(out), res.at(static_cast<std::size_t>(out)));
}

// Compares an analytic matrix with a finite-difference one entrywise, and
// checks that every entry that FD sees as nonzero is in the pattern `sp`
// (if given). Returns a description of the first mismatch, or "" if none.
inline std::string compare(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& fd,
                           const Sparsity* sp = nullptr, double rtol = 1e-6) {
  if (analytic.rows() != fd.rows() || analytic.cols() != fd.cols())
    return "shape mismatch: " + std::to_string(analytic.rows()) + "x" +
           std::to_string(analytic.cols()) + " vs fd " + std::to_string(fd.rows()) + "x" +
           std::to_string(fd.cols());
  for (int j = 0; j < fd.cols(); ++j)
    for (int i = 0; i < fd.rows(); ++i) {
      if (!close(analytic(i, j), fd(i, j), rtol))
        return "entry (" + std::to_string(i) + "," + std::to_string(j) + "): analytic " +
               std::to_string(analytic(i, j)) + " vs fd " + std::to_string(fd(i, j));
      if (sp && std::abs(fd(i, j)) > 1e-4 * std::max(1.0, fd.cwiseAbs().maxCoeff()) &&
          !sp->has(i, j))
        return "entry (" + std::to_string(i) + "," + std::to_string(j) + ") is nonzero by fd (" +
               std::to_string(fd(i, j)) + ") but missing from the pattern";
    }
  return "";
}

// Full symmetric matrix from a lower-triangle pattern and its values.
inline Eigen::MatrixXd symmetric_from_lower(const Sparsity& sp, const Vec& nz) {
  Eigen::MatrixXd l = to_dense(sp, nz);
  Eigen::MatrixXd full = l;
  for (int c = 0; c < l.cols(); ++c)
    for (int r = c + 1; r < l.rows(); ++r) full(c, r) = l(r, c);
  return full;
}

inline bool is_lower(const Sparsity& sp) {
  for (int c = 0; c < sp.cols(); ++c)
    for (int k = sp.colind()[static_cast<std::size_t>(c)];
         k < sp.colind()[static_cast<std::size_t>(c) + 1]; ++k)
      if (sp.row()[static_cast<std::size_t>(k)] < c) return false;
  return true;
}

}  // namespace symtest
