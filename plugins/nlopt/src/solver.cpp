#include "belay/nlopt/solver.hpp"

#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <span>

#include "belay/nlp/structure.hpp"
#include "belay/nlp/timed_problem.hpp"
#include "belay/nlp/violation.hpp"

namespace belay::nlopt {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Ipopt's convention (nlp_lower_bound_inf / nlp_upper_bound_inf): such bounds are absent.
bool infinite(double b) {
  return !(std::abs(b) < 1e19);
}

struct OptDeleter {
  void operator()(nlopt_opt o) const { nlopt_destroy(o); }
};
using Opt = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptDeleter>;

// Where each belay constraint row goes among NLopt's rows (-1: nowhere).
struct RowMap {
  int eq = -1;     // g - lb = 0
  int upper = -1;  // g - ub <= 0
  int lower = -1;  // lb - g <= 0
};

// Everything NLopt's callbacks need: the problem, the row maps and a cache of g and its Jacobian
// at the last point (NLopt asks for f, then the equalities, then the inequalities at one x).
struct Context {
  Context(nlp::TimedProblem& problem, const nlp::Bounds& b, const nlp::IterationCallback& cb)
      : p(problem), bounds(b), on_iteration(cb) {}

  nlp::TimedProblem& p;
  const nlp::Bounds& bounds;
  const nlp::IterationCallback& on_iteration;
  nlopt_opt opt = nullptr;
  int n = 0, m = 0;
  std::vector<RowMap> rows;
  int n_eq = 0, n_ineq = 0;
  bool print = false;

  std::vector<double> g_x, g;
  bool g_valid = false, g_ok = false;
  std::vector<double> jac_x, jac;
  bool jac_valid = false, jac_ok = false;

  int iterations = 0;
  std::vector<double> last_x;  // the last point where a gradient was asked for
  std::exception_ptr error;

  std::span<const double> in(const double* x) const { return {x, static_cast<std::size_t>(n)}; }
  bool same(const std::vector<double>& cached, const double* x) const {
    return std::equal(cached.begin(), cached.end(), x);
  }

  // g at x; false if its evaluation failed.
  bool eval_g(const double* x) {
    if (!(g_valid && same(g_x, x))) {
      g_x.assign(x, x + n);
      g.resize(static_cast<std::size_t>(m));
      g_ok = p.eval_g(in(x), g);
      g_valid = true;
    }
    return g_ok;
  }
  bool eval_jac(const double* x) {
    if (!(jac_valid && same(jac_x, x))) {
      jac_x.assign(x, x + n);
      jac.resize(static_cast<std::size_t>(p.jacobian_pattern().nnz()));
      jac_ok = p.eval_jac_g(in(x), jac);
      jac_valid = true;
    }
    return jac_ok;
  }

  // The rows of one kind (equalities, or inequalities) and their dense row-major gradients.
  void constraints(bool equalities, unsigned count, double* result, const double* x, double* grad) {
    const bool ok = eval_g(x);
    const bool jac_ok_here = grad == nullptr || eval_jac(x);
    for (int i = 0; i < m; ++i) {
      const RowMap& r = rows[static_cast<std::size_t>(i)];
      const double gi = g[static_cast<std::size_t>(i)];
      const double lb = bounds.g_lb[static_cast<std::size_t>(i)];
      const double ub = bounds.g_ub[static_cast<std::size_t>(i)];
      if (equalities) {
        if (r.eq >= 0) result[r.eq] = ok ? gi - lb : inf;
      } else {
        if (r.upper >= 0) result[r.upper] = ok ? gi - ub : inf;
        if (r.lower >= 0) result[r.lower] = ok ? lb - gi : inf;
      }
    }
    if (grad == nullptr) return;
    const auto N = static_cast<std::size_t>(n);
    std::fill(grad, grad + count * N, 0.0);
    if (!jac_ok_here) return;
    const nlp::Pattern& jp = p.jacobian_pattern();
    for (std::size_t k = 0; k < jac.size(); ++k) {
      const RowMap& r = rows[static_cast<std::size_t>(jp.row[k])];
      const auto col = static_cast<std::size_t>(jp.col[k]);
      const double v = jac[k];
      if (equalities) {
        if (r.eq >= 0) grad[static_cast<std::size_t>(r.eq) * N + col] += v;
      } else {
        if (r.upper >= 0) grad[static_cast<std::size_t>(r.upper) * N + col] += v;
        if (r.lower >= 0) grad[static_cast<std::size_t>(r.lower) * N + col] -= v;
      }
    }
  }

  double objective(const double* x, double* grad) {
    double f = 0;
    if (!p.eval_f(in(x), f) || !std::isfinite(f)) f = inf;
    if (grad == nullptr) return f;
    if (!p.eval_grad_f(in(x), std::span<double>(grad, static_cast<std::size_t>(n)))) {
      std::fill(grad, grad + n, 0.0);
      f = inf;
    }
    // A gradient is asked for at each new iterate (SLSQP's line searches ask for values only).
    ++iterations;
    last_x.assign(x, x + n);
    if (!on_iteration && !print) return f;
    double violation = inf;
    if (m == 0 || eval_g(x)) violation = nlp::violation(bounds, in(x), g).max();
    if (print) std::printf("%5d  %.10e  %.3e\n", iterations, f, violation);
    if (on_iteration && !on_iteration(iterations, f, violation, nan)) nlopt_force_stop(opt);
    return f;
  }

  // NLopt's callbacks are C: no exception may cross them.
  template <class R, class F>
  R guard(F&& f, R failed) {
    if (error) {
      nlopt_force_stop(opt);
      return failed;
    }
    try {
      return f();
    } catch (...) {
      error = std::current_exception();
      nlopt_force_stop(opt);
      return failed;
    }
  }
};

double objective_cb(unsigned, const double* x, double* grad, void* data) {
  auto& c = *static_cast<Context*>(data);
  return c.guard([&] { return c.objective(x, grad); }, inf);
}

void equalities_cb(unsigned count, double* result, unsigned, const double* x, double* grad,
                   void* data) {
  auto& c = *static_cast<Context*>(data);
  c.guard(
      [&] {
        c.constraints(true, count, result, x, grad);
        return 0;
      },
      0);
}

void inequalities_cb(unsigned count, double* result, unsigned, const double* x, double* grad,
                     void* data) {
  auto& c = *static_cast<Context*>(data);
  c.guard(
      [&] {
        c.constraints(false, count, result, x, grad);
        return 0;
      },
      0);
}

void check(nlopt_result r, nlopt_opt opt, const char* what) {
  if (r < 0) {
    const char* msg = opt ? nlopt_get_errmsg(opt) : nullptr;
    throw std::runtime_error(std::string("nlopt: ") + what + " failed (" +
                             nlopt_result_to_string(r) + ")" +
                             (msg ? std::string(": ") + msg : ""));
  }
}

double real_option(const nlp::OptionMap& o, const char* name) {
  return std::get<double>(o.at(name));
}
long int_option(const nlp::OptionMap& o, const char* name) {
  return std::get<long>(o.at(name));
}

Opt make(nlopt_algorithm algorithm, int n) {
  Opt opt(nlopt_create(algorithm, static_cast<unsigned>(n)));
  if (!opt) throw std::runtime_error("nlopt: cannot create the optimizer");
  return opt;
}

void set_tolerances(nlopt_opt opt, const nlp::OptionMap& o, bool local) {
  check(nlopt_set_ftol_rel(opt, real_option(o, local ? "local_ftol_rel" : "ftol_rel")), opt,
        "ftol_rel");
  check(nlopt_set_ftol_abs(opt, real_option(o, "ftol_abs")), opt, "ftol_abs");
  check(nlopt_set_xtol_rel(opt, real_option(o, local ? "local_xtol_rel" : "xtol_rel")), opt,
        "xtol_rel");
}

}  // namespace

nlp::Result NloptSolver::solve(nlp::Problem& problem, const nlp::Point* warm_start,
                               const nlp::IterationCallback& on_iteration) {
  const auto start = std::chrono::steady_clock::now();
  nlp::check_structure(problem);
  const int n = problem.n_var(), m = problem.n_con();
  if (warm_start && warm_start->x.size() != static_cast<std::size_t>(n))
    throw std::invalid_argument("nlopt: warm start x has " + std::to_string(warm_start->x.size()) +
                                " entries, the problem has " + std::to_string(n));
  const nlp::OptionMap& o = options_;
  const nlp::Bounds bounds = nlp::Bounds::of(problem);

  nlp::TimedProblem timed(problem);
  Context c(timed, bounds, on_iteration);
  c.n = n;
  c.m = m;
  c.print = int_option(o, "print_level") >= 1;
  c.rows.resize(static_cast<std::size_t>(m));
  for (std::size_t i = 0; i < c.rows.size(); ++i) {
    const double lb = bounds.g_lb[i], ub = bounds.g_ub[i];
    if (lb == ub && !infinite(lb)) {
      c.rows[i].eq = c.n_eq++;
      continue;
    }
    if (!infinite(ub)) c.rows[i].upper = c.n_ineq++;
    if (!infinite(lb)) c.rows[i].lower = c.n_ineq++;
  }

  // Refuse before NLopt allocates its dense matrices.
  const long max_n = int_option(o, "max_variables");
  const long max_dense = int_option(o, "max_dense_entries");
  const long nlopt_rows = c.n_eq + c.n_ineq;
  if (n > max_n)
    throw ProblemTooLarge("nlopt: the problem has " + std::to_string(n) +
                          " variables, more than max_variables = " + std::to_string(max_n) +
                          " (NLopt's algorithms are dense: SLSQP needs O((n + m)^2) memory and "
                          "O(n^3) time per iteration); raise the solver option max_variables, "
                          "or use a sparse solver such as ipopt");
  if (static_cast<double>(n) * static_cast<double>(nlopt_rows) > static_cast<double>(max_dense))
    throw ProblemTooLarge("nlopt: the dense constraint Jacobian would have " + std::to_string(n) +
                          " x " + std::to_string(nlopt_rows) + " = " +
                          std::to_string(static_cast<long>(n) * nlopt_rows) +
                          " entries, more than max_dense_entries = " + std::to_string(max_dense) +
                          "; raise the solver option max_dense_entries, or use a sparse solver "
                          "such as ipopt");

  const bool auglag = std::get<std::string>(o.at("algorithm")) == "auglag";
  Opt opt = make(auglag ? NLOPT_AUGLAG : NLOPT_LD_SLSQP, n);
  c.opt = opt.get();
  if (auglag) {
    const bool lbfgs = std::get<std::string>(o.at("local")) == "lbfgs";
    Opt local = make(lbfgs ? NLOPT_LD_LBFGS : NLOPT_LD_SLSQP, n);
    set_tolerances(local.get(), o, true);
    if (lbfgs)
      check(nlopt_set_vector_storage(local.get(),
                                     static_cast<unsigned>(int_option(o, "vector_storage"))),
            local.get(), "vector_storage");
    check(nlopt_set_local_optimizer(opt.get(), local.get()), opt.get(), "local optimizer");
  }

  std::vector<double> lb(bounds.x_lb), ub(bounds.x_ub);
  for (double& b : lb)
    if (infinite(b)) b = -HUGE_VAL;
  for (double& b : ub)
    if (infinite(b)) b = HUGE_VAL;
  check(nlopt_set_lower_bounds(opt.get(), lb.data()), opt.get(), "lower bounds");
  check(nlopt_set_upper_bounds(opt.get(), ub.data()), opt.get(), "upper bounds");
  check(nlopt_set_min_objective(opt.get(), objective_cb, &c), opt.get(), "objective");
  const double tol = real_option(o, "constraint_tol");
  if (c.n_eq > 0) {
    const std::vector<double> tols(static_cast<std::size_t>(c.n_eq), tol);
    check(nlopt_add_equality_mconstraint(opt.get(), static_cast<unsigned>(c.n_eq), equalities_cb,
                                         &c, tols.data()),
          opt.get(), "equality constraints");
  }
  if (c.n_ineq > 0) {
    const std::vector<double> tols(static_cast<std::size_t>(c.n_ineq), tol);
    check(nlopt_add_inequality_mconstraint(opt.get(), static_cast<unsigned>(c.n_ineq),
                                           inequalities_cb, &c, tols.data()),
          opt.get(), "inequality constraints");
  }
  set_tolerances(opt.get(), o, false);
  check(nlopt_set_maxeval(opt.get(), static_cast<int>(int_option(o, "maxeval"))), opt.get(),
        "maxeval");
  check(nlopt_set_maxtime(opt.get(), real_option(o, "max_time")), opt.get(), "max_time");

  std::vector<double> x(static_cast<std::size_t>(n));
  if (warm_start)
    x = warm_start->x;
  else
    problem.initial_guess(x);
  for (std::size_t j = 0; j < x.size(); ++j) x[j] = std::clamp(x[j], lb[j], ub[j]);
  const std::vector<double> x_start = x;

  if (c.print) std::printf(" iter  objective         violation\n");
  double f_opt = 0;
  const nlopt_result status = nlopt_optimize(opt.get(), x.data(), &f_opt);
  if (c.error) std::rethrow_exception(c.error);

  nlp::Result result;
  nlp::Stats& s = result.stats;
  s.status = nlopt_result_to_string(status) ? nlopt_result_to_string(status) : "UNKNOWN";
  s.iterations = c.iterations;
  s.dual_infeasibility = nan;
  nlp::Point& point = result.solution;
  const bool finite = std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
  point.x = finite ? x : (c.last_x.empty() ? x_start : c.last_x);

  double f = 0;
  s.objective = timed.eval_f(point.x, f) ? f : nan;
  std::vector<double> g(static_cast<std::size_t>(m));
  s.constraint_violation =
      timed.eval_g(point.x, g) ? nlp::violation(bounds, point.x, g).max() : inf;
  const bool converged = status == NLOPT_SUCCESS || status == NLOPT_STOPVAL_REACHED ||
                         status == NLOPT_FTOL_REACHED || status == NLOPT_XTOL_REACHED;
  // NLopt: roundoff-limited "still typically returns a useful result"; counted as acceptable
  // when the point is feasible.
  const bool feasible = s.constraint_violation <= tol;
  s.acceptable = status == NLOPT_ROUNDOFF_LIMITED && feasible;
  s.success = (converged && feasible) || s.acceptable;
  timed.write_to(s);
  s.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace belay::nlopt
