#include "belay/ipopt/solver.hpp"

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpIpoptCalculatedQuantities.hpp>
#include <coin/IpIpoptData.hpp>
#include <coin/IpOrigIpoptNLP.hpp>
#include <coin/IpTNLP.hpp>
#include <coin/IpTNLPAdapter.hpp>

#include <algorithm>
#include <chrono>
#include <exception>
#include <fstream>
#include <sstream>

#include "belay/nlp/structure.hpp"
#include "belay/nlp/timed_problem.hpp"
#include "belay/nlp/violation.hpp"
#include "journal.hpp"
#include "options.hpp"

namespace belay::ipopt {

namespace {

using Ipopt::Index;
using Ipopt::Number;

const char* status_name(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded:
      return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level:
      return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected:
      return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small:
      return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates:
      return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop:
      return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found:
      return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded:
      return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed:
      return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation:
      return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded:
      return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom:
      return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition:
      return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option:
      return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected:
      return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception:
      return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown:
      return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory:
      return "Insufficient_Memory";
    case Ipopt::Internal_Error:
      return "Internal_Error";
  }
  return "Unknown_Status";
}

// The TNLP Ipopt sees: forwards to the (timed) problem and collects the result.
class Adapter final : public Ipopt::TNLP {
 public:
  Adapter(nlp::TimedProblem& problem, const nlp::Point* warm_start,
          const nlp::IterationCallback& on_iteration)
      : p_(problem),
        bounds_(nlp::Bounds::of(problem)),
        warm_(warm_start),
        on_iteration_(on_iteration),
        n_(problem.n_var()),
        m_(problem.n_con()) {}

  // ---- results ----
  bool finalized = false;
  Ipopt::SolverReturn solver_return = Ipopt::UNASSIGNED;
  std::vector<double> x, z_L, z_U, lambda, g;
  double objective = 0;
  int iterations = 0;
  double dual_infeasibility = 0;
  bool have_dual_infeasibility = false;
  std::vector<double> callback_x;  // the last iterate seen by intermediate_callback
  std::exception_ptr error;        // thrown by an evaluation or the callback

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = n_;
    m = m_;
    nnz_jac = p_.jacobian_pattern().nnz();
    nnz_h = p_.hessian_pattern().nnz();
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    std::copy(bounds_.x_lb.begin(), bounds_.x_lb.end(), x_l);
    std::copy(bounds_.x_ub.begin(), bounds_.x_ub.end(), x_u);
    std::copy(bounds_.g_lb.begin(), bounds_.g_lb.end(), g_l);
    std::copy(bounds_.g_ub.begin(), bounds_.g_ub.end(), g_u);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x0, bool init_z, Number* zl, Number* zu,
                          Index m, bool init_lambda, Number* lam) override {
    if (init_x) {
      if (warm_)
        std::copy(warm_->x.begin(), warm_->x.end(), x0);
      else
        p_.initial_guess(std::span<double>(x0, static_cast<std::size_t>(n)));
    }
    if (init_z) {
      for (Index j = 0; j < n; ++j) {
        const auto J = static_cast<std::size_t>(j);
        const double l = warm_ && !warm_->lam_x.empty() ? warm_->lam_x[J] : 0.0;
        zl[j] = std::max(0.0, -l);
        zu[j] = std::max(0.0, l);
      }
    }
    if (init_lambda) {
      for (Index i = 0; i < m; ++i)
        lam[i] = warm_ && !warm_->lam_g.empty() ? warm_->lam_g[static_cast<std::size_t>(i)] : 0.0;
    }
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& f) override {
    return guard([&] { return p_.eval_f(in(x, n), f); });
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* grad) override {
    return guard([&] { return p_.eval_grad_f(in(x, n), out(grad, n)); });
  }
  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    return guard([&] { return p_.eval_g(in(x, n), out(g, m)); });
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index, Index nele, Index* row, Index* col,
                  Number* values) override {
    if (values == nullptr) {
      const auto& jp = p_.jacobian_pattern();
      std::copy(jp.row.begin(), jp.row.end(), row);
      std::copy(jp.col.begin(), jp.col.end(), col);
      return true;
    }
    return guard([&] { return p_.eval_jac_g(in(x, n), out(values, nele)); });
  }
  bool eval_h(Index n, const Number* x, bool, Number sigma, Index m, const Number* lam, bool,
              Index nele, Index* row, Index* col, Number* values) override {
    if (values == nullptr) {
      const auto& hp = p_.hessian_pattern();
      std::copy(hp.row.begin(), hp.row.end(), row);
      std::copy(hp.col.begin(), hp.col.end(), col);
      return true;
    }
    return guard([&] { return p_.eval_hessian(in(x, n), sigma, in(lam, m), out(values, nele)); });
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* xs, const Number* zl,
                         const Number* zu, Index m, const Number* gs, const Number* lam, Number obj,
                         const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override {
    finalized = true;
    solver_return = status;
    x.assign(xs, xs + n);
    z_L.assign(zl, zl + n);
    z_U.assign(zu, zu + n);
    g.assign(gs, gs + m);
    lambda.assign(lam, lam + m);
    objective = obj;
    if (ip_data != nullptr) iterations = ip_data->iter_count();
    if (ip_cq != nullptr) {
      try {
        dual_infeasibility = ip_cq->unscaled_curr_dual_infeasibility(Ipopt::NORM_MAX);
        have_dual_infeasibility = true;
      } catch (...) {
        // e.g. an evaluation error at the last point; keep the callback's value
      }
    }
  }

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number obj, Number inf_pr,
                             Number inf_du, Number, Number, Number, Number, Number, Index,
                             const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override {
    if (error) return false;
    iterations = iter;
    dual_infeasibility = inf_du;
    if (mode == Ipopt::RegularMode && ip_data != nullptr && ip_cq != nullptr) {
      // The current iterate in the problem's variables (Ipopt's fixed variables put back).
      auto* orig = dynamic_cast<Ipopt::OrigIpoptNLP*>(Ipopt::GetRawPtr(ip_cq->GetIpoptNLP()));
      auto* tnlp =
          orig ? dynamic_cast<Ipopt::TNLPAdapter*>(Ipopt::GetRawPtr(orig->nlp())) : nullptr;
      if (tnlp != nullptr && Ipopt::IsValid(ip_data->curr())) {
        callback_x.resize(static_cast<std::size_t>(n_));
        tnlp->ResortX(*ip_data->curr()->x(), callback_x.data());
      }
    }
    if (!on_iteration_) return true;
    try {
      return on_iteration_(iter, obj, inf_pr, inf_du);
    } catch (...) {
      error = std::current_exception();
      return false;
    }
  }

 private:
  static std::span<const double> in(const Number* p, Index n) {
    return {p, static_cast<std::size_t>(n)};
  }
  static std::span<double> out(Number* p, Index n) { return {p, static_cast<std::size_t>(n)}; }

  template <class F>
  bool guard(F&& f) {
    if (error) return false;
    try {
      return f();
    } catch (...) {
      error = std::current_exception();
      return false;
    }
  }

  nlp::TimedProblem& p_;
  nlp::Bounds bounds_;
  const nlp::Point* warm_;
  const nlp::IterationCallback& on_iteration_;
  int n_, m_;
};

void check_warm_start(const nlp::Point& w, int n, int m) {
  auto bad = [](const char* what, std::size_t got, int want) {
    throw std::invalid_argument("ipopt: warm start " + std::string(what) + " has " +
                                std::to_string(got) + " entries, the problem has " +
                                std::to_string(want));
  };
  if (w.x.size() != static_cast<std::size_t>(n)) bad("x", w.x.size(), n);
  if (!w.lam_g.empty() && w.lam_g.size() != static_cast<std::size_t>(m))
    bad("lam_g", w.lam_g.size(), m);
  if (!w.lam_x.empty() && w.lam_x.size() != static_cast<std::size_t>(n))
    bad("lam_x", w.lam_x.size(), n);
}

void fix_fixed_multipliers(nlp::TimedProblem& p, const nlp::Bounds& b, nlp::Point& point) {
  std::vector<std::size_t> fixed;
  for (std::size_t j = 0; j < b.x_lb.size(); ++j)
    if (b.x_lb[j] == b.x_ub[j]) fixed.push_back(j);
  if (fixed.empty()) return;
  const auto& jp = p.jacobian_pattern();
  std::vector<double> r(point.x.size()), jv(jp.row.size());
  if (!p.eval_grad_f(point.x, r)) return;
  if (!jv.empty() && !p.eval_jac_g(point.x, jv)) return;
  for (std::size_t k = 0; k < jv.size(); ++k)
    r[static_cast<std::size_t>(jp.col[k])] +=
        jv[k] * point.lam_g[static_cast<std::size_t>(jp.row[k])];
  for (std::size_t j : fixed) point.lam_x[j] = -r[j];
}

}  // namespace

IpoptSolver::IpoptSolver(const nlp::OptionMap& options) {
  for (const auto& [name, value] : options) set_option(name, value);
}

void IpoptSolver::set_option(const std::string& name, const nlp::OptionValue& value) {
  options_[name] = detail::check(name, value);
}

nlp::Result IpoptSolver::solve(nlp::Problem& problem, const nlp::Point* warm_start,
                               const nlp::IterationCallback& on_iteration) {
  const auto start = std::chrono::steady_clock::now();
  nlp::check_structure(problem);
  const int n = problem.n_var(), m = problem.n_con();
  if (warm_start) check_warm_start(*warm_start, n, m);

  std::string errors;  // Ipopt's error messages (declared first: the journal writes to it)
  // A fresh application: nothing carried over from an earlier solve.
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = new Ipopt::IpoptApplication(!log_sink_);
  {
    Ipopt::SmartPtr<Ipopt::Journal> capture = new detail::FunctionJournal(
        "belay_errors", Ipopt::J_ERROR, [&errors](std::string_view s) { errors.append(s); });
    app->Jnlst()->AddJournal(capture);
    if (log_sink_) {
      // Named "console" so that Ipopt applies print_level to it.
      Ipopt::SmartPtr<Ipopt::Journal> sink =
          new detail::FunctionJournal("console", Ipopt::J_ITERSUMMARY, log_sink_);
      app->Jnlst()->AddJournal(sink);
    }
  }
  Ipopt::OptionsList& options = *app->Options();
  for (const auto& [name, value] : options_) detail::set(options, name, value, errors);
  // A problem without a Hessian (a numeric integrator with first-order sensitivities only):
  // Ipopt approximates it by limited-memory quasi-Newton updates.
  if (!problem.has_hessian()) {
    auto it = options_.find("hessian_approximation");
    if (it == options_.end())
      options.SetStringValue("hessian_approximation", "limited-memory");
    else if (const auto* v = std::get_if<std::string>(&it->second); v && *v == "exact")
      throw OptionError("hessian_approximation",
                        "'exact' is impossible: this problem provides no Hessian");
  }
  const bool warm_duals = warm_start && (!warm_start->lam_g.empty() || !warm_start->lam_x.empty());
  if (warm_duals && !options_.contains("warm_start_init_point"))
    options.SetStringValue("warm_start_init_point", "yes");

  // Options file: only the one named explicitly.
  errors.clear();
  Ipopt::ApplicationReturnStatus init = Ipopt::Solve_Succeeded;
  std::string file;
  if (auto it = options_.find("option_file_name"); it != options_.end())
    file = std::get<std::string>(it->second);
  if (!file.empty()) {
    std::ifstream in(file);
    if (!in) throw OptionError("option_file_name", "cannot open Ipopt options file '" + file + "'");
    init = app->Initialize(in);
  } else {
    std::istringstream none;
    init = app->Initialize(none);
  }
  if (init != Ipopt::Solve_Succeeded)
    throw OptionError(file.empty() ? "options" : "option_file_name",
                      std::string("Ipopt could not initialize (") + status_name(init) + ")" +
                          (errors.empty() ? "" : ": " + errors));

  nlp::TimedProblem timed(problem);
  const nlp::Bounds bounds = nlp::Bounds::of(problem);
  Ipopt::SmartPtr<Adapter> adapter = new Adapter(timed, warm_start, on_iteration);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::GetRawPtr(adapter));
  if (adapter->error) std::rethrow_exception(adapter->error);

  nlp::Result result;
  nlp::Stats& s = result.stats;
  s.status = status_name(status);
  s.success = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  s.acceptable = status == Ipopt::Solved_To_Acceptable_Level;
  s.iterations = adapter->iterations;
  s.dual_infeasibility = adapter->dual_infeasibility;

  nlp::Point& point = result.solution;
  if (adapter->finalized) {
    point.x = adapter->x;
    point.lam_g = adapter->lambda;
    point.lam_x.resize(adapter->x.size());
    for (std::size_t j = 0; j < point.lam_x.size(); ++j)
      point.lam_x[j] = adapter->z_U[j] - adapter->z_L[j];
    // Ipopt 3.11 removes fixed variables (x_lb == x_ub, fixed_variable_treatment=make_parameter)
    // and returns 0 for their bound multipliers: take them from stationarity instead,
    // lam_x = -(grad f + J^T lam_g), so that the convention holds for every variable.
    fix_fixed_multipliers(timed, bounds, point);
    // Ipopt's objective and g are those of its last iterate before the projection onto the
    // original bounds (honor_original_bounds): report them at the returned x instead.
    std::vector<double> g(static_cast<std::size_t>(m));
    double f = 0;
    s.objective = timed.eval_f(point.x, f) ? f : adapter->objective;
    if (!timed.eval_g(point.x, g)) g = adapter->g;
    s.constraint_violation = nlp::violation(bounds, point.x, g).max();
  } else {
    // Ipopt stopped without a final point: the last iterate it reported, else the start.
    if (!adapter->callback_x.empty()) {
      point.x = adapter->callback_x;
    } else if (warm_start) {
      point.x = warm_start->x;
    } else {
      point.x.resize(static_cast<std::size_t>(n));
      problem.initial_guess(point.x);
    }
    std::vector<double> g(static_cast<std::size_t>(m));
    double f = 0;
    if (timed.eval_f(point.x, f)) s.objective = f;
    if (timed.eval_g(point.x, g))
      s.constraint_violation = nlp::violation(bounds, point.x, g).max();
    else
      s.constraint_violation = std::numeric_limits<double>::infinity();
  }
  timed.write_to(s);
  s.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace belay::ipopt
