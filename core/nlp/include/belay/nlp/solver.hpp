// belay::nlp::Solver — the one small interface every NLP backend implements.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "belay/nlp/problem.hpp"

namespace belay::nlp {

// Backend options as given in a config: name -> value.
using OptionValue = std::variant<bool, long, double, std::string>;
using OptionMap = std::map<std::string, OptionValue>;

// A primal-dual point; used for warm starts and as the result.
//
// Sign convention (the same for every backend; Ipopt's own, CasADi's too): at a KKT point
//
//   grad f(x) + jac g(x)^T lam_g + lam_x = 0
//
// so lam_g[i] >= 0 when g_i is at its upper bound, <= 0 at its lower bound (free sign for an
// equality), and lam_x[j] = z_U[j] - z_L[j]: >= 0 when x_j is at its upper bound, <= 0 at its
// lower bound, 0 when neither is active. Empty lam_g / lam_x mean "no duals" (a primal warm start).
struct Point {
  std::vector<double> x;
  std::vector<double> lam_g;  // constraint multipliers (m)
  std::vector<double> lam_x;  // bound multipliers z_U - z_L (n)
};

struct Stats {
  std::string status;       // the backend's own word, e.g. "Solve_Succeeded"
  bool success = false;     // converged (to tolerance or to the acceptable level)
  bool acceptable = false;  // converged only to the acceptable level
  int iterations = 0;
  double objective = 0;
  double constraint_violation = 0;  // max over constraints and bounds, unscaled, at the returned x
  double dual_infeasibility = 0;    // max norm, unscaled, as the backend computes it
  double wall_time = 0;             // s, the whole solve
  double eval_time = 0;             // s, inside Problem::eval_* (belay's own evaluations)
  int n_eval_f = 0, n_eval_grad_f = 0, n_eval_g = 0, n_eval_jac_g = 0, n_eval_hessian = 0;
};

struct Result {
  Stats stats;
  Point solution;  // the last iterate, also when the solve failed
};

// Called once per iteration with a line of the backend's log; return false to stop.
using IterationCallback =
    std::function<bool(int iteration, double objective, double inf_pr, double inf_du)>;

class Solver {
 public:
  // Names for core/plugin (Registry::create<nlp::Solver>("ipopt", options)); change the "/1"
  // when this interface changes incompatibly.
  static constexpr const char* plugin_interface = "belay::nlp::Solver/3";
  static constexpr const char* plugin_kind = "nlp_solver";

  virtual ~Solver() = default;
  virtual std::string name() const = 0;
  // Solves from the problem's initial guess, or from warm_start if given
  // (primal and, where the backend supports it, dual).
  virtual Result solve(Problem& problem, const Point* warm_start = nullptr,
                       const IterationCallback& on_iteration = {}) = 0;
};

}  // namespace belay::nlp
