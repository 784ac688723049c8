// belay bench — what each run gave (from its result.json, or its log when it has none) and the
// tables: results.csv (one row per run) and results.md (grouped by problem).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "runner.hpp"
#include "sweep.hpp"

namespace belay::app::bench {

struct Record {
  const Run* run = nullptr;
  Outcome outcome;
  std::filesystem::path dir;
  std::string status;  // the solver's word, or timeout, crashed (signal N), error (exit N), ...
  bool has_result = false;  // a result.json was written
  bool converged = false;
  std::optional<long long> variables, constraints, jacobian_nonzeros, hessian_nonzeros, iterations;
  std::optional<double> objective, violation, setup_time, solve_time, eval_time;
};

Record read_record(const Run& run, const Outcome& outcome, const std::filesystem::path& dir);

// "[3/24] B1 N=100 ms/rk4/ipopt: Solve_Succeeded 23 it 1.20 s"
std::string progress_line(const Record& r, std::size_t done, std::size_t total);

void write_csv(const std::filesystem::path& file, const std::vector<Record>& records);

struct MarkdownContext {
  std::string title;      // the sweep file
  std::string machine;    // cores, jobs, build, load
  double time_limit = 0;  // the sweep's default
  int repeat = 1;
};
void write_markdown(const std::filesystem::path& file, const Sweep& sweep,
                    const std::vector<Record>& records, const MarkdownContext& context);

// The CSV's columns, in order (documented in docs/benchmarks.md).
extern const std::vector<std::string> csv_columns;

}  // namespace belay::app::bench
