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
  auto replay = belay::app::add_replay(app);
  auto plugins = belay::app::add_plugins(app);
  auto plot = belay::app::add_plot(app);
  auto model = belay::app::add_model(app);
  auto view = belay::app::add_view(app);
  auto bench = belay::app::add_bench(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints the message or the help
    return rc == 0 ? 0 : 2;      // bad command lines are bad input
  }
  if (app.got_subcommand("solve")) return belay::app::guarded(solve);
  if (app.got_subcommand("check")) return belay::app::guarded(check);
  if (app.got_subcommand("replay")) return belay::app::guarded(replay);
  if (app.got_subcommand("plugins")) return belay::app::guarded(plugins);
  if (app.got_subcommand("plot")) return belay::app::guarded(plot);
  if (app.got_subcommand("model")) return belay::app::guarded(model);
  if (app.got_subcommand("view")) return belay::app::guarded(view);
  if (app.got_subcommand("bench")) return belay::app::guarded(bench);
  std::cout << app.help();
  return 0;
}
