// belay::ocp::Transcription — the plugin interface that turns a Problem into an NLP.
//
// Transcriptions are interchangeable objects over the same Problem (as in
// Dymos): each returns a Discretization, which owns the NLP and knows how to
// read trajectories back out of a decision vector.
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
  static constexpr const char* plugin_interface = "belay::ocp::Transcription/1";
  static constexpr const char* plugin_kind = "transcription";

  virtual ~Transcription() = default;
  virtual std::string name() const = 0;
  // integrator may be null for transcriptions that need none (collocation).
  virtual std::unique_ptr<Discretization> transcribe(
      const Problem& problem, std::shared_ptr<const Integrator> integrator) const = 0;
};

}  // namespace belay::ocp
