#include <iostream>
#include <memory>

#include "belay/nlp/solver.hpp"
#include "belay/ocp/integrator.hpp"
#include "belay/ocp/model.hpp"
#include "belay/ocp/term.hpp"
#include "belay/ocp/transcription.hpp"
#include "belay/plugin/registry.hpp"
#include "commands.hpp"

namespace belay::app {

Command add_plugins(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "plugins",
      "List every plugin found: kind, name, version, path, doc, options; and the libraries "
      "refused (another belay, plugin API or interface version, not loadable), with why");
  auto brief = std::make_shared<bool>(false);
  cmd->add_flag("--brief", *brief, "Without the options");
  return [cmd, brief] {
    (void)cmd;
    // The interfaces this belay creates, so that a plugin of an older interface version is listed
    // as refused rather than as usable (solve would refuse it at create()).
    plugin::SearchOptions options;
    options.interfaces = {
        {ocp::Model::plugin_kind, ocp::Model::plugin_interface},
        {ocp::Term::plugin_kind, ocp::Term::plugin_interface},
        {ocp::Integrator::plugin_kind, ocp::Integrator::plugin_interface},
        {ocp::Transcription::plugin_kind, ocp::Transcription::plugin_interface},
        {nlp::Solver::plugin_kind, nlp::Solver::plugin_interface},
    };
    plugin::Registry registry(options);
    std::cout << registry.describe(!*brief);
    return 0;
  };
}

}  // namespace belay::app
