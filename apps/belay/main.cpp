// belay — the command line. Subcommands are added as the modules behind them land.
#include <CLI/CLI.hpp>

#include <iostream>

#include "belay_version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"belay: solver-agnostic optimal control with run-time plugins"};
  app.set_version_flag("--version", std::string("belay ") + BELAY_VERSION_STRING);
  app.require_subcommand(0, 1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Bad input exits 2 (CLI11 would use its own codes); help and version exit 0.
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (app.get_subcommands().empty()) std::cout << app.help();
  return 0;
}
