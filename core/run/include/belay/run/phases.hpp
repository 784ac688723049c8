// belay::run phases — problems in phases: a chain of single-phase problems, each with its own
// model, horizon, schedule, terms, transcription and integrator, linked at their boundaries
// (docs/phases.md).
//
// clang-format off
//   phases:
//     - name: burn                 # unique; the prefix of its variable blocks and row families
//       start: 0                   # optional: a fixed start time (default: where the previous ends)
//       model: {...}               # then everything a single-phase problem has, but the solver
//       horizon: {...}
//       terms: {...}
//       transcription: {plugin: multiple_shooting}
//       integrator: {plugin: rk4}
//     - name: coast
//       ...
//   linkage:                       # optional, per pair of consecutive phases
//     - between: [burn, coast]
//       continuity: [h, v]         # default: every state both phases have, but the jumped ones
//       constants: {m_dry: 0.1}
//       jump: {m: m - m_dry}       # next.m(0) = a formula of the previous phase's final values
//       constraints:               # over prev.NAME (final values) and next.NAME (initial ones);
//         - next.v >= prev.v       # a bare NAME is prev.NAME
//         - {formula: next.h - prev.h, equals: 0}
//   solver: {...}
//   output: {...}
// clang-format on
//
// Each phase is transcribed by its own transcription into its own NLP; the phased NLP appends
// them (nlp::StagedProblem::append: phase p's blocks and rows under "p.", its variable blocks
// "p.x_0", ...) and adds the linkage rows over the previous phase's x_N and the next one's x_0
// (families "a>b.continuity", "a>b.jump", "a>b.constraint") and, where a phase has a fixed start
// after phases of free duration, the rows that make the durations meet it ("time.chain"). No
// transcription knows about phases. Time: each phase starts where the previous ends; its
// trajectories are shifted accordingly. A phased NLP publishes no stage structure.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "belay/nlp/staged.hpp"
#include "belay/ocp/transcription.hpp"
#include "belay/run/guess_fit.hpp"
#include "belay/run/setup.hpp"
#include "belay/sym/expr.hpp"

namespace belay::run {

// One phase: a single-phase setup (its problem, transcription, integrator; no solver).
struct PhaseSetup {
  std::string name;
  std::string key;  // "phases[1]", for errors
  std::optional<double> start;
  Setup setup;
};

// The rows between phase `prev` and phase `prev + 1`, over the symbols prev_x (its final states)
// and next_x (the next phase's initial states).
struct Linkage {
  int prev = 0;
  sym::VectorX prev_x, next_x;
  struct Row {
    std::string family;  // "continuity", "jump" or "constraint"
    sym::Expr g;
    double lower = 0, upper = 0;
  };
  std::vector<Row> rows;
};

// Where a phase's start is fixed after phases of free duration: the sum of the durations of
// phases first..last must be `duration`.
struct TimeChain {
  int first = 0, last = 0;
  double duration = 0;
};

struct PhasedProblem {
  std::vector<PhaseSetup> phases;
  std::vector<Linkage> links;  // one per pair of consecutive phases, in order
  std::vector<TimeChain> chains;
  double start = 0;                       // of the first phase
  int find(std::string_view name) const;  // -1 if none
};

// A config with `phases:` (build_setup calls it): every phase validated and built, the linkage
// resolved against the phases' states. A config::ConfigError with file, line and key for any
// mistake: an unknown phase or linkage state, a formula's unknown symbol, phases whose times
// cannot chain.
Setup build_phased_setup(config::Node document, plugin::Registry& registry);

// The phased NLP and how to read it back.
class PhasedDiscretization final : public ocp::Discretization {
 public:
  struct Part {
    std::string name;
    int var_offset = 0, n_var = 0, row_offset = 0, n_con = 0;
    std::unique_ptr<ocp::Discretization> disc;
  };
  // Each phase whose config asks for it has its guess's controls fitted (run/guess_fit.hpp) and
  // its report appended to fits, if given.
  explicit PhasedDiscretization(const PhasedProblem& problem,
                                std::vector<GuessFit>* fits = nullptr);

  nlp::StagedProblem& nlp() override { return *nlp_; }
  // Every phase's trajectories joined in time: the nodes of each phase in turn (a phase's final
  // node and the next one's first share their time), the union of the state and control names
  // (NaN where a phase has no such variable; a NaN control at each phase's final node but the
  // last, so that controls stay one per node before the last), the phases' parameters as
  // "phase.name".
  ocp::Trajectories trajectories(std::span<const double> z) const override;
  // Each phase's trajectories, its time shifted to its start.
  std::vector<ocp::Trajectories> phase_trajectories(std::span<const double> z) const;
  const std::vector<Part>& parts() const { return parts_; }
  int linkage_row_offset() const { return linkage_row0_; }
  int linkage_rows() const { return nlp_->n_con() - linkage_row0_; }

 private:
  std::unique_ptr<nlp::StagedProblem> nlp_;
  std::vector<Part> parts_;
  int linkage_row0_ = 0;
  double start_ = 0;
};

// The discretization of a setup: its transcription's, or for a phased setup the phased one. With
// guess.fit_controls the NLP's guess has its controls fitted to its states (run/guess_fit.hpp),
// one report per problem or phase appended to fits if given.
std::unique_ptr<ocp::Discretization> transcribe(const Setup& setup,
                                                std::vector<GuessFit>* fits = nullptr);

// Per phase its variables and rows, and the linkage rows ({} for a single-phase setup).
nlohmann::json phase_summary(const ocp::Discretization& disc);

}  // namespace belay::run
