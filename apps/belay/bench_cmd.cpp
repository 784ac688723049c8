// belay bench: a sweep of problems x sizes x transcriptions x integrators x solvers, each run a
// `belay solve` process of this same executable with a wall-time limit; then results.csv,
// results.md and plots (drawn by plot/belay_bench_plot.py, if Python and matplotlib are there).
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "belay/config/error.hpp"
#include "belay/plugin/registry.hpp"
#include "belay_version.hpp"
#include "bench/report.hpp"
#include "bench/runner.hpp"
#include "bench/sweep.hpp"
#include "commands.hpp"

namespace belay::app {

namespace fs = std::filesystem;

namespace {

struct BenchArgs {
  std::string file;
  std::string out;
  int jobs = 0;
  double time_limit = 0;
  bool dry_run = false;
  bool no_plots = false;
  std::vector<std::string> formats{"png", "svg"};
};

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-./=:+,") == std::string::npos)
    return s;
  std::string r = "'";
  for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return r + "'";
}

std::string command_line(const std::vector<std::string>& argv) {
  std::string r;
  for (const auto& a : argv) r += (r.empty() ? "" : " ") + shell_quote(a);
  return r;
}

std::string load_average() {
  std::ifstream is("/proc/loadavg");
  std::string one;
  return is >> one ? one : std::string("?");
}

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::string(v) : fallback;
}

// $BELAY_BENCH_PLOT_SCRIPT, else the installed copy next to this executable's share/belay, else
// the source tree's (running from the build tree); empty if none exists.
std::string plot_script(const fs::path& exe) {
  if (const char* env = std::getenv("BELAY_BENCH_PLOT_SCRIPT"); env && *env)
    return fs::is_regular_file(env) ? std::string(env) : std::string();
  const fs::path installed =
      (exe.parent_path() / BELAY_BENCH_PLOT_SCRIPT_INSTALLED).lexically_normal();
  if (fs::is_regular_file(installed)) return installed.string();
  return fs::is_regular_file(BELAY_BENCH_PLOT_SCRIPT_SOURCE)
             ? std::string(BELAY_BENCH_PLOT_SCRIPT_SOURCE)
             : std::string();
}

// Draws the plots; a warning (never an error: the tables are the result) if it cannot.
void draw_plots(const fs::path& exe, const fs::path& out, const std::vector<std::string>& formats) {
  const std::string script = plot_script(exe);
  const std::string python = env_or("BELAY_PYTHON", "/usr/bin/python3");
  auto warn = [](const std::string& why) {
    std::cerr << "belay: warning: no plots: " << why << "; the tables are written\n";
  };
  if (script.empty()) return warn("the plot script belay_bench_plot.py was not found");
  if (access(python.c_str(), X_OK) != 0)
    return warn(python + " is not there (set BELAY_PYTHON to a Python 3 with matplotlib)");
  std::string fmts;
  for (const auto& f : formats) fmts += (fmts.empty() ? "" : ",") + f;
  bench::Job job{
      {python, script, (out / "results.csv").string(), (out / "plots").string(), "--format", fmts},
      out / "plots.log",
      300,
      {}};
  const auto o = bench::run_jobs({job}, 1, [](std::size_t, const bench::Outcome&) {});
  std::ifstream is(job.log);
  std::stringstream log;
  log << is.rdbuf();
  if (o[0].kind == bench::Outcome::Kind::exited && o[0].exit_code == 0) {
    std::cout << fmt::format("belay: plots written to {}\n", (out / "plots").string());
    return;
  }
  std::string why = log.str();
  while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
  warn(why.empty() ? "the plot script failed (see " + job.log.string() + ")" : why);
}

}  // namespace

Command add_bench(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "bench",
      "Run a sweep of problems x transcriptions x integrators x solvers x sizes, each in its own "
      "process with a time limit; write results.csv, results.md and plots");
  auto a = std::make_shared<BenchArgs>();
  cmd->add_option("sweep", a->file, "Sweep file (YAML; format below)")->required();
  cmd->add_option("-o,--output", a->out,
                  "Output directory (default: out/bench/<sweep file name>); runs go to its "
                  "runs/<run>/ (result.json, log.txt, command.txt)");
  cmd->add_option("-j,--jobs", a->jobs, "Runs at once (default: the sweep's jobs, else the cores)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--time-limit", a->time_limit,
                  "Wall-time limit of every run [s], replacing the sweep's")
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--dry-run", a->dry_run, "Validate the sweep and print its runs; run nothing");
  cmd->add_flag("--no-plots", a->no_plots, "Write the tables only");
  cmd->add_option("--format", a->formats, "Plot formats, comma-separated")
      ->delimiter(',')
      ->check(CLI::IsMember({"png", "svg"}))
      ->capture_default_str();
  cmd->footer(
      std::string(bench::sweep_format_help) +
      "\n\nExit codes: 0 every run gave a result (converged or not: statuses are data), 1 some "
      "run gave none (timeout, crash, error), 2 bad input (nothing was run), 130 interrupted.\n"
      "Environment: BELAY_PYTHON (default /usr/bin/python3, with matplotlib), "
      "BELAY_BENCH_PLOT_SCRIPT.");
  return [a] {
    plugin::Registry registry;
    bench::Sweep sw;
    try {
      sw = bench::load_sweep(a->file, registry);
    } catch (const config::ConfigError& e) {
      std::cerr << "belay: error in sweep:\n" << e.what() << "\n";
      return 2;
    }
    if (a->time_limit > 0)
      for (auto& r : sw.runs) r.time_limit = a->time_limit;
    const int cores = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    const int jobs = a->jobs > 0 ? a->jobs : (sw.jobs > 0 ? sw.jobs : cores);
    const fs::path out =
        a->out.empty() ? fs::path("out") / "bench" / fs::path(a->file).stem() : fs::path(a->out);
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec)
      throw std::runtime_error("cannot find this executable (/proc/self/exe): " + ec.message());

    // Runs with the longest limits start first, so that a long run does not start last and
    // leave the other cores idle while it ends; the tables keep the sweep's order.
    std::vector<std::size_t> order(sw.runs.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
      return sw.runs[x].time_limit > sw.runs[y].time_limit;
    });
    std::vector<bench::Job> jobs_list;
    for (std::size_t k : order) {
      const auto& r = sw.runs[k];
      bench::Job j;
      j.argv = {exe.string(), "solve", r.config.string()};
      // The child runs this very executable, even if a rebuild replaces the file meanwhile.
      j.executable = "/proc/self/exe";
      for (const auto& s : r.sets) {
        j.argv.push_back("--set");
        j.argv.push_back(s.text);
      }
      j.argv.push_back("-o");
      j.argv.push_back((out / "runs" / r.slug).string());
      j.log = out / "runs" / r.slug / "log.txt";
      j.time_limit = r.time_limit;
      jobs_list.push_back(std::move(j));
    }
    for (const auto& n : sw.notes) std::cout << "belay: note: " << n << "\n";
    if (a->dry_run) {
      std::cout << fmt::format("{}: ok, {} runs\n", a->file, sw.runs.size());
      for (std::size_t i = 0; i < sw.runs.size(); ++i)
        std::cout << fmt::format("[{}] {} (time limit {:g} s)\n  {}\n", i + 1,
                                 sw.runs[order[i]].label, sw.runs[order[i]].time_limit,
                                 command_line(jobs_list[i].argv));
      return 0;
    }

    // Each run starts from an empty directory, so that no earlier result is taken for its own.
    for (std::size_t i = 0; i < sw.runs.size(); ++i) {
      const fs::path dir = out / "runs" / sw.runs[order[i]].slug;
      fs::remove_all(dir);
      fs::create_directories(dir);
      std::ofstream(dir / "command.txt") << command_line(jobs_list[i].argv) << "\n";
    }
    const std::string load_before = load_average();
    std::cout << fmt::format("belay: {} runs, {} at a time, output in {}\n", sw.runs.size(), jobs,
                             out.string());
    std::cout.flush();
    std::vector<bench::Record> records(sw.runs.size());
    std::size_t finished = 0;
    const auto outcomes =
        bench::run_jobs(jobs_list, jobs, [&](std::size_t j, const bench::Outcome& o) {
          const std::size_t i = order[j];
          records[i] = bench::read_record(sw.runs[i], o, out / "runs" / sw.runs[i].slug);
          std::cout << bench::progress_line(records[i], ++finished, sw.runs.size()) << "\n";
          std::cout.flush();
        });
    for (std::size_t j = 0; j < sw.runs.size(); ++j)
      if (const std::size_t i = order[j]; !records[i].run)
        records[i] = bench::read_record(sw.runs[i], outcomes[j], out / "runs" / sw.runs[i].slug);

    char date[32] = "";
    const std::time_t now = std::time(nullptr);
    std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
    bench::MarkdownContext ctx;
    ctx.title = a->file;
    ctx.machine = fmt::format(
        "{}, belay {} ({} build), {} cores, {} runs at a time, load average {} before and {} after",
        date, BELAY_VERSION_STRING, BELAY_BUILD_TYPE, cores, jobs, load_before, load_average());
    ctx.time_limit = a->time_limit > 0 ? a->time_limit : sw.time_limit;
    ctx.repeat = sw.repeat;
    bench::write_csv(out / "results.csv", records);
    bench::write_markdown(out / "results.md", sw, records, ctx);
    std::cout << fmt::format("belay: tables written to {} and {}\n", (out / "results.csv").string(),
                             (out / "results.md").string());
    if (!a->no_plots && !bench::interrupted()) draw_plots(exe, out, a->formats);

    if (bench::interrupted()) {
      std::cerr << "belay: interrupted; the tables hold the runs that ended\n";
      return 130;
    }
    int without = 0;
    for (const auto& r : records) without += !r.has_result;
    if (without > 0) {
      std::cerr << fmt::format("belay: {} of {} runs gave no result (see the status column)\n",
                               without, records.size());
      return 1;
    }
    return 0;
  };
}

}  // namespace belay::app
