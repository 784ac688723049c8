// belay::run::fit_guess_controls — the config's `guess: {fit_controls: true}`.
//
// Fits the controls of a transcribed problem's initial guess to its guessed states
// (nlp/control_fit.hpp) and writes them into the NLP's guess, so that every solver starts there.
// What moves: the model's controls on every interval and a collocation's inner points. What
// stays: every node's states, the time steps (per_interval) and the global parameters (a free T).
#pragma once

#include <string>

#include "belay/nlp/control_fit.hpp"
#include "belay/nlp/staged.hpp"
#include "belay/ocp/problem.hpp"

namespace belay::run {

// What one fit did: the phase's name ("" for a problem without phases) and the report.
struct GuessFit {
  std::string phase;
  nlp::ControlFitReport report;
};

// Throws std::invalid_argument if the NLP has no stage structure or its guess does not evaluate.
nlp::ControlFitReport fit_guess_controls(const ocp::Problem& problem, nlp::StagedProblem& nlp,
                                         const nlp::ControlFitOptions& options = {});

}  // namespace belay::run
