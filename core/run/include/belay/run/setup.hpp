// belay::run — from a problem config to the objects that solve it.
//
// A problem config (YAML) names a model, the horizon and schedule, terms, a
// transcription with its integrator and an NLP solver, each a plugin with its
// own options. load_setup() reads it (with base overlays and --set
// overrides), validates every part before anything is built, creates the
// plugins through the registry and assembles the ocp::Problem. Any mistake is
// a config::ConfigError with file, line, key and what was expected.
//
// clang-format off
//   base:          [scenario.yaml, options/extra.yaml]   # optional: overlays, merged in order
//   model:         {plugin: cart_pole, options: {...}}
//   horizon:       {intervals: 100, time: fixed, T: 2}
//                  # or time: free (T, T_bounds), or time: per_interval (dt_bounds, dt_guess,
//                  # dt_per_action)
//   schedule:      [{action: D, intervals: 10}, {actions: [D, F], intervals: 10, repeat: 4}]
//   states:        {q1: {lower: -2, upper: 2, guess: 0}}   # overrides of the model's bounds
//   controls:      {u: {lower: -20, upper: 20}}            # and guesses
//   guess:         {states: {from: [...], to: [...]}, controls: {value: [...]},
//                   fit_controls: false, fit_margin: 0}    # run/guess_fit.hpp
//   terms:         {initial: {plugin: initial_state, options: {...}}, ...}   # or a list
//   transcription: {plugin: multiple_shooting, options: {}}
//   integrator:    {plugin: rk4, options: {substeps: 1}}
//   solver:        {plugin: ipopt, options: {tol: 1.0e-8}}
//   output:        {...}                                   # free-form: plots, viewer
// clang-format on
// A config with `phases:` instead is a chain of such problems (run/phases.hpp).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "belay/config/node.hpp"
#include "belay/config/schema.hpp"
#include "belay/nlp/solver.hpp"
#include "belay/ocp/integrator.hpp"
#include "belay/ocp/problem.hpp"
#include "belay/ocp/transcription.hpp"
#include "belay/plugin/registry.hpp"

namespace belay::run {

struct PhasedProblem;  // run/phases.hpp

// A plugin in use: which one, from where.
struct PluginUse {
  std::string role;  // "model", "terms[2]", "transcription", ...
  std::string kind, name, version, path;
};

struct Setup {
  std::filesystem::path file;
  config::Node config;  // the resolved document (bases merged, overrides applied)
  std::shared_ptr<ocp::Problem> problem;
  std::shared_ptr<ocp::Transcription> transcription;
  std::shared_ptr<ocp::Integrator> integrator;  // may be null
  std::shared_ptr<nlp::Solver> solver;          // null if the config has no solver section
  std::vector<PluginUse> plugins;
  // guess.fit_controls: solves fit the guess's controls to its states first (run/guess_fit.hpp).
  bool fit_controls = false;
  double fit_margin = 0;  // guess.fit_margin (nlp::ControlFitOptions::margin)
  // A problem in phases (a config with `phases:`, run/phases.hpp): its phases and linkage; then
  // problem, transcription and integrator are null, and run::transcribe() builds the NLP.
  std::shared_ptr<const PhasedProblem> phased;
};

// The schema of the top-level document (plugin options are validated by each plugin's own schema).
config::Schema problem_schema();

Setup load_setup(const std::filesystem::path& file, const std::vector<std::string>& overrides,
                 plugin::Registry& registry);
// The same from an already loaded document (e.g. for tests).
Setup build_setup(config::Node document, plugin::Registry& registry);

}  // namespace belay::run
