// belay bench — the sweep file: problems x sizes x transcriptions x integrators x solvers,
// validated completely before anything runs and expanded into one Run per process.
//
// Every run is `belay solve <config> --set ... -o <dir>`: what a sweep varies is expressed as
// --set assignments on the problem's own config, so each run can be repeated by hand from the
// command line in its directory (command.txt).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "belay/config/error.hpp"
#include "belay/config/node.hpp"
#include "belay/plugin/registry.hpp"

namespace belay::app::bench {

// One --set assignment and where, in the sweep (or an overlay), it was written, so that an error
// found when the problem is built points there rather than at "--set ...".
struct Assignment {
  std::string text;  // "key.path=value"
  config::Location where;
};

struct Run {
  int index = 0;  // in expansion order
  std::string problem, size_name, size, transcription, integrator, solver;
  int repeat = 0;  // 0-based
  std::filesystem::path config;
  std::vector<Assignment> sets;
  double time_limit = 0;                 // s of wall time
  std::vector<std::string> solve_flags;  // belay solve's own flags, from the sweep's solve: section
  std::string label;                     // "B1 N=100 ms/rk4/ipopt"
  std::string slug;                      // "B1-N100-ms-rk4-ipopt", the run directory's name
};

struct ProblemInfo {
  std::string name, config, size_name, size_key;
};

struct Sweep {
  std::filesystem::path file;
  double time_limit = 600;
  int jobs = 0;  // 0: the number of cores
  int repeat = 1;
  std::vector<ProblemInfo> problems;  // in sweep order (tables and plots follow it)
  std::vector<Run> runs;
  std::vector<std::string> notes;  // optional plugins left out, and similar
};

// Reads, validates and expands a sweep file. Every problem of every run is built (plugins
// created, options validated, terms placed; not transcribed) so that nothing fails later for a
// reason the input could have shown. Errors are config::ConfigError with file:line:column and the
// key; errors in a problem config reached through a run name the run.
Sweep load_sweep(const std::filesystem::path& file, plugin::Registry& registry);

// The command line of a run: `EXE solve CONFIG FLAGS... --set ... -o OUT_DIR`.
std::vector<std::string> solve_command(const std::string& exe, const Run& run,
                                       const std::filesystem::path& out_dir);

// The value of a node as YAML flow text, which parses back to the same document (used for --set).
std::string flow_yaml(const config::Node& node);

// The reference of the format (for --help and the docs).
extern const char* const sweep_format_help;

}  // namespace belay::app::bench
