// belay::ocp::Transcription — the plugin interface that turns a Problem into an NLP.
//
// Transcriptions are interchangeable objects over the same Problem (as in
// Dymos): each returns a Discretization, which owns the NLP and knows how to
// read trajectories back out of a decision vector.
//
// What every transcription does (belay's own are built on one kit, transcriptions/common, which
// does all of it; a new one should be too):
//
//   nodes       N intervals, nodes k = 0..N; interval k has the controls u_k (the model's
//               controls, plus "dt" last when the horizon is per_interval), piecewise constant
//               over the interval, and its length h_k: T/N (fixed), T/N with T the parameter
//               "T" (free), or the dt control (per_interval).
//   variables   [x_0, u_0, c_0, x_1, ..., x_{N-1}, u_{N-1}, c_{N-1}, x_N, p]: c_k the method's
//               inner state points of interval k (none for multiple shooting), p the problem's
//               parameters. Variable blocks "x_k", "u_k", "c_k" (when not empty) and "p".
//   rows        in this order: the method's rows between nodes (continuity, defects), interval
//               by interval; the dt_per_action rows dt_{k+1} - dt_k = 0 inside each schedule
//               span (family "dt_per_action"); then each term in the order of the problem, node
//               by node of its placement (node N skipped for a term that needs controls), each
//               term traced once per variant (a node with controls; node N without).
//   costs       a term's cost at its nodes; its running cost integrated over interval k by the
//               method's own quadrature (the integrator for multiple shooting).
//   bounds      the problem's state bounds at every state point (nodes and inner points); the
//               control, dt and parameter bounds; then each term's boxes, at the nodes of its
//               placement only (a control or dt box not at node N), later terms overriding
//               earlier ones; a box on an unknown name is an error naming the known ones.
//   guess       the problem's guess per node and interval (else the components' guesses),
//               inner points interpolated linearly between their two nodes, dt at dt_guess;
//               finally every guess clipped into its bounds.
//   stages      the NLP publishes its stage structure (nlp/stage_structure.hpp): stage k owns
//               x_k and u_k (with dt_k and c_k), the last stage x_N, p are the parameters.
//   discrete    a model with Model::has_discrete_step() is stepped by its own discrete_step()
//   step        if the transcription honours_discrete_step() (multiple shooting), and refused
//               otherwise, with an error naming the model.
//
// Errors are std::invalid_argument naming the transcription and the cause.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "belay/nlp/staged.hpp"
#include "belay/ocp/integrator.hpp"
#include "belay/ocp/problem.hpp"

namespace belay::ocp {

// Trajectories read from a decision vector.
struct Trajectories {
  std::vector<double> time;  // node times, size N+1
  std::vector<std::string> state_names, control_names, parameter_names;
  Eigen::MatrixXd x;  // nx x (N+1)
  Eigen::MatrixXd u;  // nu x N (controls incl. "dt" if per-interval)
  Eigen::VectorXd p;  // parameters
};

class Discretization {
 public:
  virtual ~Discretization() = default;
  virtual nlp::StagedProblem& nlp() = 0;
  virtual Trajectories trajectories(std::span<const double> z) const = 0;
};

class Transcription {
 public:
  static constexpr const char* plugin_interface = "belay::ocp::Transcription/4";
  static constexpr const char* plugin_kind = "transcription";

  virtual ~Transcription() = default;
  virtual std::string name() const = 0;
  // Whether a model's own discrete_step() is used (see above); false: such a model is refused.
  virtual bool honours_discrete_step() const { return false; }
  // integrator may be null for transcriptions that need none (collocation).
  virtual std::unique_ptr<Discretization> transcribe(
      const Problem& problem, std::shared_ptr<const Integrator> integrator) const = 0;
};

}  // namespace belay::ocp
