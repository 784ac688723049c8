#include "belay/nlp/derivative_check.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "belay/nlp/structure.hpp"

namespace belay::nlp {

namespace {

// Keeps the worst entries and the counts of one derivative.
class Tracker {
 public:
  Tracker(DerivativeCheck& out, double tolerance, int keep)
      : out_(out), tolerance_(tolerance), keep_(std::max(keep, 0)) {
    out_.checked = true;
  }

  void compare(int row, int col, double exact, double fd, bool in_pattern) {
    const double error = std::abs(exact - fd) / std::max(1.0, std::abs(fd));
    if (!(error > 0) && !std::isnan(error)) return;
    const double e = std::isnan(error) ? std::numeric_limits<double>::infinity() : error;
    if (e > tolerance_) ++out_.n_failed;
    out_.max_error = std::max(out_.max_error, e);
    if (keep_ == 0) return;
    out_.worst.push_back({row, col, exact, fd, e, in_pattern});
    if (out_.worst.size() > 4 * static_cast<std::size_t>(keep_)) trim();
  }

  void finish() { trim(); }

 private:
  void trim() {
    auto by_error = [](const DerivativeEntry& a, const DerivativeEntry& b) {
      return a.error > b.error;
    };
    auto& w = out_.worst;
    if (w.size() > static_cast<std::size_t>(keep_)) {
      std::nth_element(w.begin(), w.begin() + keep_, w.end(), by_error);
      w.resize(static_cast<std::size_t>(keep_));
    }
    std::sort(w.begin(), w.end(), by_error);
  }

  DerivativeCheck& out_;
  double tolerance_;
  int keep_;
};

// A sparse matrix stored by columns, duplicates summed when scattered.
struct Columns {
  std::vector<std::vector<std::pair<int, double>>> col;

  Columns(int cols) : col(static_cast<std::size_t>(cols)) {}
  void add(int r, int c, double v) { col[static_cast<std::size_t>(c)].emplace_back(r, v); }
  // Writes column c into dense (length rows) and marks its pattern; clear() undoes it.
  void scatter(int c, std::vector<double>& dense, std::vector<char>& mark) const {
    for (auto [r, v] : col[static_cast<std::size_t>(c)]) {
      dense[static_cast<std::size_t>(r)] += v;
      mark[static_cast<std::size_t>(r)] = 1;
    }
  }
  void clear(int c, std::vector<double>& dense, std::vector<char>& mark) const {
    for (auto [r, v] : col[static_cast<std::size_t>(c)]) {
      dense[static_cast<std::size_t>(r)] = 0;
      mark[static_cast<std::size_t>(r)] = 0;
    }
  }
};

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void describe(std::ostringstream& s, const char* name, const DerivativeCheck& c, double tol) {
  s << "  " << name << ": ";
  if (!c.checked) {
    s << "not checked\n";
    return;
  }
  s << "max error " << fmt(c.max_error) << ", " << c.n_failed << " entr"
    << (c.n_failed == 1 ? "y" : "ies") << " above tolerance " << fmt(tol) << "\n";
  for (const auto& e : c.worst) {
    s << "    (" << e.row << ", " << e.col << "): exact " << fmt(e.exact) << "  fd "
      << fmt(e.finite_difference) << "  error " << fmt(e.error)
      << (e.in_pattern ? "" : "  (not in pattern)") << (e.error > tol ? "  FAIL" : "") << "\n";
  }
}

}  // namespace

std::string DerivativeReport::summary() const {
  std::ostringstream s;
  s << "derivative check: " << (ok ? "ok" : "FAILED") << "\n";
  describe(s, "grad f", gradient, tolerance);
  describe(s, "jac g", jacobian, tolerance);
  describe(s, "hessian", hessian, tolerance);
  if (!problems.empty()) {
    s << "  problems:\n";
    for (const auto& p : problems) s << "    " << p << "\n";
  }
  return s.str();
}

DerivativeReport check_derivatives(Problem& problem, std::span<const double> x_in,
                                   const DerivativeCheckOptions& options) {
  const int n = problem.n_var(), m = problem.n_con();
  const auto N = static_cast<std::size_t>(std::max(n, 0));
  const auto M = static_cast<std::size_t>(std::max(m, 0));
  if (x_in.size() != N)
    throw std::invalid_argument("check_derivatives: x has " + std::to_string(x_in.size()) +
                                " entries, the problem has " + std::to_string(n) + " variables");
  if (!options.lambda.empty() && options.lambda.size() != M)
    throw std::invalid_argument("check_derivatives: lambda has " +
                                std::to_string(options.lambda.size()) +
                                " entries, the problem has " + std::to_string(m) + " constraints");

  DerivativeReport report;
  report.tolerance = options.tolerance;
  auto fail = [&](std::string what) {
    report.ok = false;
    report.problems.push_back(std::move(what));
  };

  // Malformed patterns cannot be checked (their indices may be out of range).
  bool jac_pattern_ok = true, hess_pattern_ok = true;
  for (const auto& p : structure_problems(problem, 1000000)) {
    const bool jac = p.rfind("Jacobian", 0) == 0, hess = p.rfind("Hessian", 0) == 0;
    if (jac) jac_pattern_ok = false;
    if (hess) hess_pattern_ok = false;
    if ((jac && (options.jacobian || options.hessian)) || (hess && options.hessian)) fail(p);
  }
  bool jac_ok = options.jacobian && jac_pattern_ok;
  // A problem without a Hessian has nothing to check there.
  bool hess_ok =
      options.hessian && problem.has_hessian() && hess_pattern_ok && (m == 0 || jac_pattern_ok);

  std::vector<double> lambda = options.lambda;
  if (lambda.empty()) {
    lambda.resize(M);
    for (std::size_t i = 0; i < M; ++i)
      lambda[i] = (i % 2 ? -1.0 : 1.0) * (0.5 + 0.25 * static_cast<double>(i % 5));
  }
  const double sigma = options.sigma;
  const Pattern& jp = problem.jacobian_pattern();
  const Pattern& hp = problem.hessian_pattern();

  std::vector<double> x(x_in.begin(), x_in.end());

  // Exact derivatives at x.
  std::vector<double> grad(N);
  bool grad_ok = options.gradient;
  if (grad_ok && !problem.eval_grad_f(x, grad)) grad_ok = false, fail("eval_grad_f failed at x");

  Columns jac_cols(std::max(n, 0));
  if (jac_ok) {
    std::vector<double> v(jp.row.size());
    if (!problem.eval_jac_g(x, v)) {
      jac_ok = false;
      fail("eval_jac_g failed at x");
    } else {
      for (std::size_t k = 0; k < v.size(); ++k) jac_cols.add(jp.row[k], jp.col[k], v[k]);
    }
  }
  Columns hess_cols(std::max(n, 0));
  if (hess_ok) {
    std::vector<double> v(hp.row.size());
    if (!problem.eval_hessian(x, sigma, lambda, v)) {
      hess_ok = false;
      fail("eval_hessian failed at x");
    } else {
      for (std::size_t k = 0; k < v.size(); ++k) {
        hess_cols.add(hp.row[k], hp.col[k], v[k]);
        if (hp.row[k] != hp.col[k]) hess_cols.add(hp.col[k], hp.row[k], v[k]);
      }
    }
  }

  std::optional<Tracker> tg, tj, th;
  if (grad_ok) tg.emplace(report.gradient, options.tolerance, options.max_reported);
  if (jac_ok) tj.emplace(report.jacobian, options.tolerance, options.max_reported);
  if (hess_ok) th.emplace(report.hessian, options.tolerance, options.max_reported);

  // Work buffers.
  std::vector<double> gp(M), gm(M), dense_m(M, 0.0), dense_n(N, 0.0);
  std::vector<char> mark_m(M, 0), mark_n(N, 0);
  std::vector<double> gradp(N), gradm(N), jvp(jp.row.size()), jvm(jp.row.size());
  std::vector<double> lagp(N), lagm(N);

  // sigma grad f + J^T lambda at the current x (in place); false if an evaluation fails.
  auto lagrangian_gradient = [&](std::vector<double>& out, std::vector<double>& jv) {
    if (!problem.eval_grad_f(x, out)) return false;
    for (auto& v : out) v *= sigma;
    if (m > 0) {
      if (!problem.eval_jac_g(x, jv)) return false;
      for (std::size_t k = 0; k < jv.size(); ++k)
        out[static_cast<std::size_t>(jp.col[k])] +=
            jv[k] * lambda[static_cast<std::size_t>(jp.row[k])];
    }
    return true;
  };

  for (int j = 0; j < n; ++j) {
    const auto J = static_cast<std::size_t>(j);
    const double xj = x[J];
    const double h = options.step * std::max(1.0, std::abs(xj));
    const double xp = xj + h, xm = xj - h;
    const double denom = xp - xm;
    const std::string at = " at x +- h e_" + std::to_string(j);

    bool fp_ok = true, gp_ok = true, lp_ok = true;
    double fp = 0, fm = 0;
    x[J] = xp;
    if (tg && !problem.eval_f(x, fp)) fp_ok = false;
    if (tj && m > 0 && !problem.eval_g(x, gp)) gp_ok = false;
    if (th && !lagrangian_gradient(lagp, jvp)) lp_ok = false;
    x[J] = xm;
    if (tg && fp_ok && !problem.eval_f(x, fm)) fp_ok = false;
    if (tj && m > 0 && gp_ok && !problem.eval_g(x, gm)) gp_ok = false;
    if (th && lp_ok && !lagrangian_gradient(lagm, jvm)) lp_ok = false;
    x[J] = xj;

    if (tg) {
      if (!fp_ok)
        fail("eval_f failed" + at);
      else
        tg->compare(0, j, grad[J], (fp - fm) / denom, true);
    }
    if (tj && m > 0) {
      if (!gp_ok) {
        fail("eval_g failed" + at);
      } else {
        jac_cols.scatter(j, dense_m, mark_m);
        for (std::size_t i = 0; i < M; ++i)
          tj->compare(static_cast<int>(i), j, dense_m[i], (gp[i] - gm[i]) / denom, mark_m[i] != 0);
        jac_cols.clear(j, dense_m, mark_m);
      }
    }
    if (th) {
      if (!lp_ok) {
        fail("eval_grad_f or eval_jac_g failed" + at);
      } else {
        hess_cols.scatter(j, dense_n, mark_n);
        for (std::size_t i = 0; i < N; ++i)
          th->compare(static_cast<int>(i), j, dense_n[i], (lagp[i] - lagm[i]) / denom,
                      mark_n[i] != 0);
        hess_cols.clear(j, dense_n, mark_n);
      }
    }
  }
  for (auto* t : {&tg, &tj, &th})
    if (*t) (*t)->finish();

  if (report.gradient.n_failed || report.jacobian.n_failed || report.hessian.n_failed)
    report.ok = false;
  return report;
}

}  // namespace belay::nlp
