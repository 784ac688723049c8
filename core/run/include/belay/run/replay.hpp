// belay::run replay — re-evaluates a saved result independently of the solver's word: the problem
// is rebuilt from the config stored in result.json (the same plugins), transcribed again, and
// every constraint row and variable bound is evaluated at the saved decision vector. The report
// gives, per term family (continuity, underactuation, rope_pull_only, anchor, contact_surface,
// no_slip, friction_cone, flight, ...), the number of rows and the largest violation — the
// distance of g outside [lower, upper] — and the same for the variable boxes.
#pragma once

#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "belay/nlp/staged.hpp"
#include "belay/plugin/registry.hpp"
#include "belay/run/setup.hpp"

namespace belay::run {

struct FamilyCheck {
  std::string family;
  int rows = 0;
  double max_violation = 0;  // 0 if every row is within its bounds
  int worst_row = -1;        // NLP row of the largest violation (-1: none)
};

struct ReplayReport {
  std::vector<FamilyCheck> families;  // in order of first use
  double bound_violation = 0;         // largest violation of a variable box
  std::string worst_bound;            // "x_12[3]" (variable block and index), or ""
  double objective = 0;
  // Stationarity, when multipliers are given: the largest |grad f + J^T lambda_g + lambda_x|
  // (lambda_x = z_U - z_L), and where it is.
  double dual_infeasibility = 0;
  std::string worst_dual;
  double max_violation() const;
  bool within(double tol) const { return max_violation() <= tol; }
};

// Evaluates the NLP at z (of size n_var, else std::invalid_argument); with multipliers (of sizes
// n_con and n_var) also the stationarity of the Lagrangian.
ReplayReport replay(nlp::StagedProblem& nlp, std::span<const double> z,
                    std::span<const double> lambda_g = {}, std::span<const double> lambda_x = {});

// The setup of a result.json document (its "config"), loaded with the registry's plugins.
// Throws std::invalid_argument if the document is not a belay result.
Setup setup_from_result(const nlohmann::json& result, plugin::Registry& registry);

nlohmann::json to_json(const ReplayReport& report, double tol);

}  // namespace belay::run
