#include <iostream>
#include <memory>

#include "belay/plugin/registry.hpp"
#include "commands.hpp"

namespace belay::app {

Command add_plugins(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "plugins", "List every plugin found: kind, name, version, path, doc, options");
  auto brief = std::make_shared<bool>(false);
  cmd->add_flag("--brief", *brief, "Without the options");
  return [cmd, brief] {
    (void)cmd;
    plugin::Registry registry;
    std::cout << registry.describe(!*brief);
    return 0;
  };
}

}  // namespace belay::app
