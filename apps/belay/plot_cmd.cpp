// belay plot: figures of a result.json, drawn by the Python script belay_plot.py (matplotlib).
// The command checks its input itself, so that bad input is exit code 2 whatever the
// interpreter does, then runs the script and reports a failure of it as exit code 1.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "belay/run/result_file.hpp"
#include "commands.hpp"

extern char** environ;

namespace belay::app {

namespace fs = std::filesystem;

namespace {

struct PlotArgs {
  std::string file;
  std::string out;
  std::vector<std::string> formats{"png", "svg"};
};

// Throws std::invalid_argument, naming the file, unless it is a belay result.json.
void check_result(const std::string& file) {
  (void)run::read_result(file);
}

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}

// The plot script: $BELAY_PLOT_SCRIPT, else the installed copy relative to this executable,
// else the one in the source tree (running from the build tree). Empty if none exists.
std::string find_script(std::vector<std::string>& tried) {
  if (const char* env = std::getenv("BELAY_PLOT_SCRIPT"); env && *env) {
    tried.emplace_back(env);
    return fs::is_regular_file(env) ? std::string(env) : std::string();
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path() / BELAY_PLOT_SCRIPT_INSTALLED;
    tried.push_back(installed.lexically_normal().string());
    if (fs::is_regular_file(installed)) return installed.lexically_normal().string();
  }
  tried.emplace_back(BELAY_PLOT_SCRIPT_SOURCE);
  return fs::is_regular_file(BELAY_PLOT_SCRIPT_SOURCE) ? std::string(BELAY_PLOT_SCRIPT_SOURCE)
                                                       : std::string();
}

// Runs argv[0] with the arguments, the same stdout and stderr; its exit code, or -1 with
// a message if it could not be started or did not exit normally.
int run(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::cout.flush();
  std::cerr.flush();
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  if (err != 0) {
    std::cerr << fmt::format("belay: cannot run {}: {}\n", args[0], std::strerror(err));
    return -1;
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) {
      std::cerr << fmt::format("belay: waiting for {}: {}\n", args[0], std::strerror(errno));
      return -1;
    }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  std::cerr << fmt::format("belay: {} was killed by signal {}\n", args[0],
                           WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  return -1;
}

}  // namespace

Command add_plot(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "plot", "Draw the figures of a result.json (states, controls, dt; rope-biped figures)");
  auto a = std::make_shared<PlotArgs>();
  cmd->add_option("result", a->file, "A result.json written by belay solve")->required();
  cmd->add_option("-o,--output", a->out,
                  "Output directory (default: a 'plots' directory next to the result)");
  cmd->add_option("--format", a->formats, "Figure formats, comma-separated")
      ->delimiter(',')
      ->check(CLI::IsMember({"png", "svg"}))
      ->capture_default_str();
  cmd->footer(
      "Environment: BELAY_PYTHON (interpreter, default /usr/bin/python3, which needs "
      "matplotlib), BELAY_PLOT_SCRIPT (the plot script).");
  return [a] {
    check_result(a->file);
    const std::string out =
        a->out.empty() ? (fs::path(a->file).parent_path() / "plots").string() : a->out;
    std::vector<std::string> tried;
    const std::string script = find_script(tried);
    if (script.empty()) {
      std::cerr << "belay: the plot script belay_plot.py was not found; looked for:\n";
      for (const auto& t : tried) std::cerr << "  " << t << "\n";
      return 1;
    }
    std::string formats;
    for (const auto& f : a->formats) formats += (formats.empty() ? "" : ",") + f;
    const std::string python = env_or("BELAY_PYTHON", "/usr/bin/python3");
    const int rc = run({python, script, a->file, out, "--format", formats});
    if (rc != 0) {
      std::cerr << fmt::format("belay: the plotter failed ({} {}{})\n", python, script,
                               rc > 0 ? fmt::format(" exited with {}", rc) : "");
      return 1;
    }
    std::cout << fmt::format("belay: figures written to {}\n", out);
    return 0;
  };
}

}  // namespace belay::app
