// belay::run — writing a solve's result: one self-describing result.json (the resolved config,
// plugins with versions, solver status and statistics, every trajectory by name, the node times
// under "time", multipliers, and under "visual" what a viewer draws: the model's and the terms'
// visual descriptions, see ocp/visual.hpp) plus one CSV per trajectory, so that a plot, a
// comparison, a replay or a 3D view needs nothing else. A phased problem (run/phases.hpp) adds one
// block per phase under "phases" (its time, states, controls, parameters, quantities, schedule)
// and its linkage rows under "linkage"; the top-level trajectories join the phases in time.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "belay/nlp/solver.hpp"
#include "belay/ocp/transcription.hpp"
#include "belay/run/setup.hpp"

namespace belay::run {

// NLP size and the breakdown of rows by term family.
nlohmann::json nlp_summary(nlp::StagedProblem& nlp);
// The stage structure in brief ({"available": false, "reason": ...} if there is none): the
// number of stages and parameters, the dynamics form, the largest nx, nu and row counts per stage.
nlohmann::json stage_summary(nlp::Problem& nlp);

// What the caller knows about the solve beyond its result.
struct SolveInfo {
  // s: config, plugins, problem and transcription (stats.setup_time), so that a benchmark can
  // tell it from the solve.
  std::optional<double> setup_time;
  std::string warm_start;  // the result.json the solve started from ("warm_start.file"), or ""
  std::string guess_from;  // the result.json resampled into the guess ("guess_from.file"), or ""
  nlohmann::json continuation;  // the coarse solves before this one ("continuation"), or null
  nlohmann::json guess_fit;     // the guess's control fits, one per problem or phase, or null
  bool warm_duals = false;      // it started from that result's multipliers too
  // Why the solve was stopped before the backend ended it ("interrupted", "time_limit"; see
  // SolveStop), or "". When set it is the result's "status" (and the backend's word moves to
  // "solver_status"), "success" is false and the decision vector is the last iterate.
  std::string stopped;
};

nlohmann::json result_json(const Setup& setup, ocp::Discretization& disc, const nlp::Result& result,
                           const SolveInfo& info = {});

// Writes result.json, states.csv, controls.csv (and parameters in the JSON) into dir (created).
void write_result(const std::filesystem::path& dir, const Setup& setup, ocp::Discretization& disc,
                  const nlp::Result& result, const SolveInfo& info = {});

// A warm start from a saved result (its "decision_vector", and with duals its "multipliers")
// for `problem`, whose variables (and with duals, rows) must be the result's in number: else
// std::invalid_argument naming both sizes. NaN entries (a failed evaluation written as null) are
// refused too. Any config with the same model, horizon and schedule fits: e.g. a relaxed problem
// (fewer rows) whose solution starts the full one.
nlp::Point warm_start_from(const nlohmann::json& result, const nlp::Problem& problem, bool duals);

// An initial guess for `problem` resampled from a saved result of the same model on another grid:
// mesh continuation, a coarse problem solved first and the fine one started from its solution.
// The result's schedule must have the problem's actions in the same order (span lengths may
// differ); each span is mapped onto the other linearly in its intervals (the whole horizon when
// the problem has no schedule): node j of a span of n intervals sits at the result's fractional
// node i0 + j n_r / n. States and node times are interpolated linearly there, an interval's
// controls are those of the result's interval holding its midpoint, and with a per_interval
// horizon its dt is the difference of the interpolated node times (clamped to the dt bounds by
// the transcription). std::invalid_argument names what does not match (a state or control
// missing, a span's action, a non-number).
ocp::Guess guess_from_result(const nlohmann::json& result, const ocp::Problem& problem);

// The --set overrides that make `problem`'s config a coarser grid for mesh continuation: each
// schedule span's intervals times `factor` (0 < factor < 1), rounded, at least 1, the schedule
// written out span by span (the whole horizon's intervals without one), and with a per_interval
// horizon the dt bounds and guess scaled by the ratio of the interval counts, so that an action
// can last as long as on the fine grid. std::invalid_argument for a factor outside (0, 1) or a
// grid that would not be coarser.
std::vector<std::string> coarse_overrides(const ocp::Problem& problem, double factor);

}  // namespace belay::run
