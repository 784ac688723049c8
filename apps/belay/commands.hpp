// The belay subcommands. Each registers its options on the CLI and runs;
// run functions return the process exit code: 0 success, 1 solver failure
// (results still written), 2 bad input.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace belay::app {

using Command = std::function<int()>;

Command add_solve(CLI::App& app);
Command add_check(CLI::App& app);
Command add_replay(CLI::App& app);
Command add_plugins(CLI::App& app);
Command add_plot(CLI::App& app);
Command add_model(CLI::App& app);
Command add_view(CLI::App& app);
Command add_bench(CLI::App& app);

// Runs f, turning bad-input exceptions into a message on stderr and exit code 2.
int guarded(const std::function<int()>& f);

}  // namespace belay::app
