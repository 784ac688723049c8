// The Legendre-Gauss-Radau scheme on [0, 1]: points, differentiation matrix, quadrature weights.
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>

#include "belay/transcriptions/direct_collocation.hpp"

namespace belay::transcriptions {

namespace {

// Monomial coefficients (lowest power first) of the Legendre polynomial P_n.
std::vector<double> legendre_coefficients(int n) {
  std::vector<double> prev{1.0}, cur{0.0, 1.0};
  if (n == 0) return prev;
  for (int m = 1; m < n; ++m) {
    // (m + 1) P_{m+1} = (2m + 1) s P_m - m P_{m-1}
    std::vector<double> next(static_cast<std::size_t>(m) + 2, 0.0);
    for (std::size_t i = 0; i < cur.size(); ++i) next[i + 1] += (2.0 * m + 1) * cur[i];
    for (std::size_t i = 0; i < prev.size(); ++i) next[i] -= m * prev[i];
    for (double& c : next) c /= m + 1.0;
    prev = std::move(cur);
    cur = std::move(next);
  }
  return cur;
}

// r(s) = P_d(s) - P_{d-1}(s) and its derivative, by the three-term recurrence.
void radau_polynomial(int d, double s, double& r, double& dr) {
  double p0 = 1, p1 = s, dp0 = 0, dp1 = 1;  // P_0, P_1 and their derivatives
  for (int m = 1; m < d; ++m) {
    const double p2 = ((2.0 * m + 1) * s * p1 - m * p0) / (m + 1.0);
    const double dp2 = ((2.0 * m + 1) * (p1 + s * dp1) - m * dp0) / (m + 1.0);
    p0 = p1;
    p1 = p2;
    dp0 = dp1;
    dp1 = dp2;
  }
  // Now p1 = P_d, p0 = P_{d-1} (for d = 1: P_1 and P_0).
  r = p1 - p0;
  dr = dp1 - dp0;
}

}  // namespace

RadauScheme radau_scheme(int degree) {
  if (degree < 1 || degree > 10)
    throw std::invalid_argument("radau_scheme: degree " + std::to_string(degree) +
                                " is outside 1..10");
  const int d = degree;
  // Coefficients of r = P_d - P_{d-1}, then the companion matrix of r / (leading coefficient).
  std::vector<double> c = legendre_coefficients(d);
  const std::vector<double> c1 = legendre_coefficients(d - 1);
  for (std::size_t i = 0; i < c1.size(); ++i) c[i] -= c1[i];
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(d, d);
  for (int i = 1; i < d; ++i) companion(i, i - 1) = 1.0;
  for (int i = 0; i < d; ++i)
    companion(i, d - 1) = -c[static_cast<std::size_t>(i)] / c[static_cast<std::size_t>(d)];
  const Eigen::EigenSolver<Eigen::MatrixXd> eig(companion, false);
  std::vector<double> s(static_cast<std::size_t>(d));
  for (int i = 0; i < d; ++i) s[static_cast<std::size_t>(i)] = eig.eigenvalues()[i].real();
  std::sort(s.begin(), s.end());
  // Newton refinement; the roots are simple, and s = 1 is one of them (P_n(1) = 1 for all n).
  for (double& root : s) {
    for (int it = 0; it < 8; ++it) {
      double r = 0, dr = 0;
      radau_polynomial(d, root, r, dr);
      if (dr == 0) break;
      root -= r / dr;
    }
  }
  s.back() = 1.0;

  RadauScheme sc;
  sc.degree = d;
  sc.tau.resize(static_cast<std::size_t>(d) + 1);
  sc.tau[0] = 0.0;
  for (int j = 0; j < d; ++j)
    sc.tau[static_cast<std::size_t>(j) + 1] = (1.0 + s[static_cast<std::size_t>(j)]) / 2.0;

  // Differentiation matrix of the Lagrange basis on tau_0..tau_d, from barycentric weights.
  const int n = d + 1;
  std::vector<double> w(static_cast<std::size_t>(n), 1.0);
  for (int i = 0; i < n; ++i)
    for (int m = 0; m < n; ++m)
      if (m != i)
        w[static_cast<std::size_t>(i)] /=
            sc.tau[static_cast<std::size_t>(i)] - sc.tau[static_cast<std::size_t>(m)];
  sc.D = Eigen::MatrixXd::Zero(d, n);
  for (int j = 1; j < n; ++j) {
    double diag = 0;
    for (int i = 0; i < n; ++i) {
      if (i == j) continue;
      const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
      const double v = (w[ui] / w[uj]) / (sc.tau[uj] - sc.tau[ui]);
      sc.D(j - 1, i) = v;
      diag -= v;
    }
    sc.D(j - 1, j) = diag;
  }

  // Quadrature weights on tau_1..tau_d: sum_j b_j tau_j^q = 1 / (q + 1), q = 0..d-1.
  Eigen::MatrixXd V(d, d);
  Eigen::VectorXd moments(d);
  for (int q = 0; q < d; ++q) {
    moments[q] = 1.0 / (q + 1.0);
    for (int j = 0; j < d; ++j) V(q, j) = std::pow(sc.tau[static_cast<std::size_t>(j) + 1], q);
  }
  const Eigen::VectorXd b = V.fullPivLu().solve(moments);
  sc.weights.assign(b.data(), b.data() + d);
  return sc;
}

}  // namespace belay::transcriptions
