// belay bench: a sweep of problems x sizes x transcriptions x integrators x solvers, each run a
// `belay solve` process of this same executable with a wall-time limit; then results.csv,
// results.md and plots (drawn by plot/belay_bench_plot.py, if Python and matplotlib are there).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "belay/config/error.hpp"
#include "belay/plugin/registry.hpp"
#include "belay_version.hpp"
#include "bench/report.hpp"
#include "bench/runner.hpp"
#include "bench/slurm.hpp"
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
  // Slurm
  bool slurm = false, wait = false;
  std::string collect, resubmit, partition, mem;
  int array_max = 0;
  double poll = 10;
};

std::string command_line(const std::vector<std::string>& argv) {
  std::string r;
  for (const auto& a : argv) r += (r.empty() ? "" : " ") + bench::shell_quote(a);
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

// ---- Slurm (bench/slurm.hpp) ----

std::string utc_now(const char* format) {
  char buf[40] = "";
  const std::time_t now = std::time(nullptr);
  std::strftime(buf, sizeof buf, format, std::gmtime(&now));
  return buf;
}

// "sbatch is not on PATH" for the first missing program, else empty.
std::string missing_programs(const std::vector<std::string>& names) {
  for (const auto& n : names)
    if (bench::find_program(n).empty())
      return n + " is not on PATH (is Slurm installed, and its client commands on PATH?)";
  return "";
}

fs::path manifest_path(const fs::path& out) {
  return out / "slurm" / "sweep.json";
}

std::vector<std::string> job_ids(const bench::SlurmSweep& s) {
  std::vector<std::string> jobs;
  for (const auto& b : s.submissions) jobs.push_back(b.job);
  return jobs;
}

// The tasks of these jobs that Slurm still has pending or running (squeue; empty if Slurm no
// longer knows the jobs). False if squeue failed for another reason.
bool active_tasks(const std::vector<std::string>& jobs, bench::TaskStates& active,
                  std::string& error) {
  active.clear();
  // One job at a time: squeue refuses a list with a job it has forgotten.
  for (const auto& job : jobs) {
    std::string out;
    const int rc = bench::run_capture({"squeue", "-h", "-r", "-j", job, "-o", "%i|%T"}, out);
    if (rc != 0) {
      if (out.find("Invalid job id") != std::string::npos) continue;  // purged: ended
      error = out;
      return false;
    }
    for (auto& [id, st] : bench::parse_squeue(out))
      if (bench::active_state(st.state)) active[id] = st;
  }
  return true;
}

// Polls squeue until no task of `jobs` is pending or running, with a progress line whenever
// the counts change. False if squeue kept failing for 5 minutes.
bool wait_for(const std::vector<std::string>& jobs, std::size_t tasks, double poll) {
  std::string last, error;
  auto failing_since = std::chrono::steady_clock::now();
  bool failing = false;
  for (;;) {
    bench::TaskStates active;
    if (!active_tasks(jobs, active, error)) {
      const auto now = std::chrono::steady_clock::now();
      if (!failing) failing_since = now;
      failing = true;
      if (now - failing_since > std::chrono::minutes(5)) {
        std::cerr << "belay: squeue has failed for 5 minutes; stopped waiting: " << error << "\n";
        return false;
      }
    } else {
      failing = false;
      std::size_t pending = 0;
      for (const auto& [id, st] : active) pending += st.state == "PENDING";
      const std::size_t running = active.size() - pending;
      const std::string line = fmt::format(
          "belay: Slurm job {}: {} of {} runs ended, {} running, {} pending", fmt::join(jobs, ","),
          tasks - std::min(tasks, active.size()), tasks, running, pending);
      if (line != last) {
        std::cout << line << "\n";
        std::cout.flush();
        last = line;
      }
      if (active.empty()) return true;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(poll));
  }
}

// Writes the tables (and plots) of what the tasks left; exit code as a local sweep's.
int collect(const bench::SlurmSweep& s, const BenchArgs& a, const fs::path& exe) {
  std::vector<std::string> sources;
  const auto states = bench::query_states(job_ids(s), sources);
  const auto records = bench::slurm_records(s, states);
  std::set<std::string> nodes;
  std::size_t pending = 0;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto m = bench::read_marker(records[i].dir / "slurm.txt");
    if (m.present && !m.node.empty()) nodes.insert(m.node);
    pending += bench::active_state(records[i].status);
    std::cout << bench::progress_line(records[i], i + 1, records.size()) << "\n";
  }
  bench::MarkdownContext ctx;
  ctx.title = s.title;
  std::vector<std::string> jobs = job_ids(s);
  ctx.machine = fmt::format(
      "{}, belay {} ({} build), on Slurm: job{} {}, one CPU per run, on {}; states from {}",
      utc_now("%Y-%m-%d"), BELAY_VERSION_STRING, BELAY_BUILD_TYPE, jobs.size() > 1 ? "s" : "",
      fmt::join(jobs, ", "),
      nodes.empty() ? std::string("no node yet") : fmt::format("{}", fmt::join(nodes, ", ")),
      sources.empty() ? std::string("the runs' markers only")
                      : fmt::format("{} and the runs' markers", fmt::join(sources, ", ")));
  ctx.time_limit = s.sweep.time_limit;
  ctx.repeat = s.sweep.repeat;
  bench::write_csv(s.out / "results.csv", records);
  bench::write_markdown(s.out / "results.md", s.sweep, records, ctx);
  std::cout << fmt::format("belay: tables written to {} and {}\n", (s.out / "results.csv").string(),
                           (s.out / "results.md").string());
  if (sources.empty())
    std::cerr << "belay: warning: neither sacct nor squeue answered; the states are the runs' "
                 "own markers\n";
  if (!a.no_plots) draw_plots(exe, s.out, a.formats);
  int without = 0;
  for (const auto& r : records) without += !r.has_result;
  if (without > 0) {
    std::cerr << fmt::format("belay: {} of {} runs gave no result{} (see the status column)\n",
                             without, records.size(),
                             pending ? fmt::format(", {} of them not ended yet", pending) : "");
    return 1;
  }
  return 0;
}

// Submits `tasks` (run indices) as one job array: their directories emptied, the batch script
// and the manifest written. 0, or 2 if sbatch refused (nothing was submitted).
int submit(bench::SlurmSweep& s, const std::vector<int>& tasks, const BenchArgs& a,
           const fs::path& exe) {
  double longest = 0;
  for (int t : tasks)
    longest = std::max(longest, s.sweep.runs[static_cast<std::size_t>(t)].time_limit);
  const int minutes = bench::slurm_minutes(longest);
  const fs::path dir = s.out / "slurm";
  fs::create_directories(dir / "logs");
  const std::size_t k = s.submissions.size() + 1;
  const fs::path script = dir / fmt::format("job-{}.sh", k);
  {
    std::ofstream os(script);
    os << bench::job_script(s, tasks, exe, minutes);
    if (!os) throw std::runtime_error("cannot write " + script.string());
  }
  fs::permissions(script, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                              fs::perms::others_read | fs::perms::others_exec);
  {
    std::ofstream os(dir / "runs.txt");
    os << "# task  run directory (runs/)  run\n";
    for (const auto& r : s.sweep.runs) os << r.index << " " << r.slug << " " << r.label << "\n";
  }
  // Each run starts from an empty directory, so that no earlier result is taken for its own.
  for (int t : tasks) {
    const auto& r = s.sweep.runs[static_cast<std::size_t>(t)];
    const fs::path rd = s.out / "runs" / r.slug;
    fs::remove_all(rd);
    fs::create_directories(rd);
    const std::vector<std::string> argv = bench::solve_command(exe.string(), r, rd);
    std::ofstream(rd / "command.txt") << command_line(argv) << "\n";
  }
  bench::SbatchOptions o;
  o.partition = a.partition;
  o.mem = a.mem;
  o.array_max = a.array_max;
  o.time_minutes = minutes;
  o.job_name = "belay-bench-" + fs::path(s.title).stem().string();
  const std::string spec = bench::array_spec(tasks, a.array_max);
  const auto argv = bench::sbatch_argv(o, spec, script, dir / "logs", fs::current_path());
  std::string out;
  const int rc = bench::run_capture(argv, out);
  std::string id = out.substr(0, out.find_first_of(";\n"));
  if (rc != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
    std::cerr << "belay: sbatch refused the job array (exit " << rc << "): " << out << "\n  "
              << command_line(argv) << "\n";
    return 2;
  }
  s.submissions.push_back({id, tasks, minutes, utc_now("%Y-%m-%dT%H:%M:%SZ")});
  std::sort(s.submissions.back().tasks.begin(), s.submissions.back().tasks.end());
  bench::write_manifest(manifest_path(s.out), s);
  std::cout << fmt::format(
      "belay: submitted {} runs as Slurm job array {} (tasks {}, time limit {} min each)\n"
      "belay: collect with: belay bench --collect {}\n",
      tasks.size(), id, spec, minutes, bench::shell_quote(s.out.string()));
  std::cout.flush();
  return 0;
}

}  // namespace

Command add_bench(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "bench",
      "Run a sweep of problems x transcriptions x integrators x solvers x sizes, each in its own "
      "process with a time limit; write results.csv, results.md and plots");
  auto a = std::make_shared<BenchArgs>();
  cmd->add_option("sweep", a->file, "Sweep file (YAML; format below)");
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
  const std::string slurm = "Slurm";
  cmd->add_flag("--slurm", a->slurm,
                "Submit the runs as one Slurm job array (sbatch) instead of running them here; "
                "prints the job id")
      ->group(slurm);
  cmd->add_flag("--wait", a->wait,
                "With --slurm, --resubmit or --collect: wait until the array's tasks have ended "
                "(polling squeue), then collect")
      ->group(slurm);
  cmd->add_option("--collect", a->collect,
                  "Write the tables and plots of a submitted sweep's output directory from what "
                  "its runs left (unfinished runs with Slurm's state)")
      ->group(slurm);
  cmd->add_option("--resubmit", a->resubmit,
                  "Submit again the runs of a submitted sweep's output directory that gave no "
                  "result and are not pending or running")
      ->group(slurm);
  cmd->add_option("--partition", a->partition, "Slurm partition (default: the cluster's)")
      ->group(slurm);
  cmd->add_option("--mem", a->mem, "Memory per run, as sbatch --mem takes it (e.g. 4G)")
      ->group(slurm);
  cmd->add_option("--array-max", a->array_max, "At most K runs of the array at once")
      ->check(CLI::PositiveNumber)
      ->group(slurm);
  cmd->add_option("--poll", a->poll, "Seconds between squeue polls of --wait")
      ->check(CLI::PositiveNumber)
      ->capture_default_str()
      ->group(slurm);
  cmd->footer(
      std::string(bench::sweep_format_help) +
      "\n\nExit codes: 0 every run gave a result (converged or not: statuses are data), 1 some "
      "run gave none (timeout, crash, error), 2 bad input (nothing was run), 130 interrupted; "
      "with --slurm and no --wait, 0 once submitted.\n"
      "Slurm: --slurm submits task i of one job array for run i; Slurm's time limit is the "
      "longest run limit rounded up to minutes; a run with a shorter limit stops at its own "
      "(timeout), one that Slurm stops is TIMEOUT. See docs/benchmarks.md.\n"
      "Environment: BELAY_PYTHON (default /usr/bin/python3, with matplotlib), "
      "BELAY_BENCH_PLOT_SCRIPT.");
  return [a] {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (ec)
      throw std::runtime_error("cannot find this executable (/proc/self/exe): " + ec.message());
    auto bad = [](const std::string& why) {
      std::cerr << "belay: bench: " << why << "\n";
      return 2;
    };
    const bool on_slurm = a->slurm || !a->collect.empty() || !a->resubmit.empty();
    if (!a->collect.empty() || !a->resubmit.empty()) {
      if (!a->collect.empty() && !a->resubmit.empty())
        return bad("--collect and --resubmit exclude each other");
      if (!a->file.empty())
        return bad(
            "a sweep file and --collect/--resubmit exclude each other (the directory "
            "holds its runs)");
      if (a->slurm) return bad("--slurm is for a sweep file; --resubmit submits again");
      if (a->dry_run) return bad("--dry-run is for a sweep file");
      std::vector<std::string> need;
      if (!a->resubmit.empty()) need.push_back("sbatch");
      if (a->wait) need.push_back("squeue");
      if (const auto m = missing_programs(need); !m.empty())
        return bad(fmt::format("--{}: {}", a->resubmit.empty() ? "wait" : "resubmit", m));
      if (!a->collect.empty() &&
          (!a->partition.empty() || !a->mem.empty() || a->array_max > 0 || a->time_limit > 0))
        return bad("--partition, --mem, --array-max and --time-limit are for a submission");
      bench::SlurmSweep s;
      try {
        s = bench::read_manifest(manifest_path(a->collect.empty() ? a->resubmit : a->collect));
      } catch (const std::runtime_error& e) {
        return bad(e.what());
      }
      if (!a->resubmit.empty()) {
        std::vector<std::string> sources;
        const auto records = bench::slurm_records(s, bench::query_states(job_ids(s), sources));
        std::vector<int> tasks;
        std::size_t active = 0;
        for (const auto& r : records) {
          if (bench::active_state(r.status))
            ++active;
          else if (!r.has_result)
            tasks.push_back(r.run->index);
        }
        if (active > 0)
          std::cout << fmt::format("belay: {} runs are still pending or running; left alone\n",
                                   active);
        if (tasks.empty()) {
          std::cout << "belay: every other run gave a result; nothing to resubmit\n";
          return a->wait && active
                     ? (wait_for(job_ids(s), records.size(), a->poll) ? collect(s, *a, exe) : 1)
                     : 0;
        }
        if (a->time_limit > 0)
          for (int t : tasks) s.sweep.runs[static_cast<std::size_t>(t)].time_limit = a->time_limit;
        if (const int rc = submit(s, tasks, *a, exe); rc != 0) return rc;
      }
      if (a->wait && !wait_for(job_ids(s), s.sweep.runs.size(), a->poll)) return 1;
      if (!a->resubmit.empty() && !a->wait) return 0;
      return collect(s, *a, exe);
    }
    if (a->file.empty()) return bad("give a sweep file (or --collect DIR, --resubmit DIR)");
    if (!on_slurm && (a->wait || !a->partition.empty() || !a->mem.empty() || a->array_max > 0))
      return bad("--wait, --partition, --mem and --array-max need --slurm");
    if (a->slurm) {
      // At once, before the sweep is validated (which builds every problem).
      std::vector<std::string> need = {"sbatch"};
      if (a->wait) need.push_back("squeue");
      if (const auto m = missing_programs(need); !m.empty()) return bad("--slurm: " + m);
      if (a->jobs > 0) return bad("-j is for local runs; Slurm places the runs (--array-max)");
    }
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
    if (a->slurm) {
      bench::SlurmSweep s;
      s.sweep = std::move(sw);
      s.title = a->file;
      // The tasks run elsewhere, later, maybe from another directory: absolute paths.
      s.out = fs::absolute(out).lexically_normal();
      s.sweep.file = fs::absolute(s.sweep.file);
      for (auto& r : s.sweep.runs) r.config = fs::absolute(r.config).lexically_normal();
      for (const auto& n : s.sweep.notes) std::cout << "belay: note: " << n << "\n";
      std::vector<int> tasks;
      for (const auto& r : s.sweep.runs) tasks.push_back(r.index);
      if (a->dry_run) {
        std::cout << fmt::format("{}: ok, {} runs; the batch script of the array:\n\n{}", a->file,
                                 tasks.size(),
                                 bench::job_script(s, tasks, exe, bench::slurm_minutes([&] {
                                                     double m = 0;
                                                     for (const auto& r : s.sweep.runs)
                                                       m = std::max(m, r.time_limit);
                                                     return m;
                                                   }())));
        return 0;
      }
      // A new submission into a directory whose earlier array still runs would mix the two.
      if (fs::is_regular_file(manifest_path(s.out)) && !bench::find_program("squeue").empty()) {
        try {
          const auto old = bench::read_manifest(manifest_path(s.out));
          bench::TaskStates active;
          std::string error;
          if (!old.submissions.empty() && active_tasks(job_ids(old), active, error) &&
              !active.empty())
            return bad(fmt::format(
                "{} holds runs of Slurm job {} that are still pending or running; wait for them, "
                "scancel them, or give another -o",
                s.out.string(), fmt::join(job_ids(old), ",")));
        } catch (const std::runtime_error&) {
          // An unreadable old manifest is replaced.
        }
      }
      fs::create_directories(s.out);
      fs::remove(s.out / "results.csv");
      fs::remove(s.out / "results.md");
      if (const int rc = submit(s, tasks, *a, exe); rc != 0) return rc;
      if (!a->wait) return 0;
      if (!wait_for(job_ids(s), s.sweep.runs.size(), a->poll)) return 1;
      return collect(s, *a, exe);
    }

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
      j.argv = bench::solve_command(exe.string(), r, out / "runs" / r.slug);
      // The child runs this very executable, even if a rebuild replaces the file meanwhile.
      j.executable = "/proc/self/exe";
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
