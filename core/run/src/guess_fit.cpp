#include "belay/run/guess_fit.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace belay::run {

nlp::ControlFitReport fit_guess_controls(const ocp::Problem& problem, nlp::StagedProblem& nlp,
                                         const nlp::ControlFitOptions& options) {
  const int n = nlp.n_var();
  // The transcription kit names its variable blocks x_k, u_k (the model's controls, then dt if
  // per_interval), c_k (inner points) and p.
  const int nu_model = problem.controls().size();
  const int nu = nu_model + (problem.horizon().mode == ocp::TimeMode::per_interval ? 1 : 0);
  std::vector<unsigned char> movable(static_cast<std::size_t>(n), 0);
  for (const nlp::Block& b : nlp.variable_blocks()) {
    if (b.name.starts_with("u_")) {
      if (b.size != nu)
        throw std::logic_error("fit_guess_controls: block " + b.name + " has " +
                               std::to_string(b.size) + " entries, the problem " +
                               std::to_string(nu) + " controls");
      for (int i = 0; i < nu_model; ++i) movable[static_cast<std::size_t>(b.offset + i)] = 1;
    } else if (b.name.starts_with("c_")) {
      for (int i = 0; i < b.size; ++i) movable[static_cast<std::size_t>(b.offset + i)] = 1;
    }
  }
  std::vector<double> x(static_cast<std::size_t>(n));
  nlp.initial_guess(x);
  const nlp::ControlFitReport report = nlp::fit_controls(nlp, x, movable, options);
  for (int j = 0; j < n; ++j)
    if (movable[static_cast<std::size_t>(j)]) nlp.set_guess(j, x[static_cast<std::size_t>(j)]);
  return report;
}

}  // namespace belay::run
