// belay — the command line.
#include <CLI/CLI.hpp>

#include <iostream>

#include "belay_version.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"belay: solver-agnostic optimal control with run-time plugins"};
  app.set_version_flag("--version", std::string("belay ") + BELAY_VERSION_STRING);
  app.require_subcommand(0, 1);
  auto solve = belay::app::add_solve(app);
  auto check = belay::app::add_check(app);
  auto plugins = belay::app::add_plugins(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints the message or the help
    return rc == 0 ? 0 : 2;      // bad command lines are bad input
  }
  if (app.got_subcommand("solve")) return belay::app::guarded(solve);
  if (app.got_subcommand("check")) return belay::app::guarded(check);
  if (app.got_subcommand("plugins")) return belay::app::guarded(plugins);
  std::cout << app.help();
  return 0;
}
