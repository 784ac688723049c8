// belay::run — writing a solve's result: one self-describing result.json (the
// resolved config, plugins with versions, solver status and statistics, every
// trajectory by name, the node times under "time", multipliers) plus one CSV
// per trajectory, so that a plot, a comparison or a replay needs nothing else.
#pragma once

#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "belay/nlp/solver.hpp"
#include "belay/ocp/transcription.hpp"
#include "belay/run/setup.hpp"

namespace belay::run {

// NLP size and the breakdown of rows by term family.
nlohmann::json nlp_summary(nlp::StagedProblem& nlp);

// setup_time (s: config, plugins, problem and transcription, measured by the caller) is written
// as stats.setup_time when given, so that a benchmark can tell it from the solve.
nlohmann::json result_json(const Setup& setup, ocp::Discretization& disc, const nlp::Result& result,
                           std::optional<double> setup_time = std::nullopt);

// Writes result.json, states.csv, controls.csv (and parameters in the JSON) into dir (created).
void write_result(const std::filesystem::path& dir, const Setup& setup, ocp::Discretization& disc,
                  const nlp::Result& result, std::optional<double> setup_time = std::nullopt);

// A warm start from a saved result (its "decision_vector", and with duals its "multipliers")
// for `problem`, whose variables (and with duals, rows) must be the result's in number: else
// std::invalid_argument naming both sizes. NaN entries (a failed evaluation written as null) are
// refused too. Any config with the same model, horizon and schedule fits: e.g. a relaxed problem
// (fewer rows) whose solution starts the full one.
nlp::Point warm_start_from(const nlohmann::json& result, const nlp::Problem& problem, bool duals);

}  // namespace belay::run
