#include "slurm.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include <nlohmann/json.hpp>

extern char** environ;

namespace belay::app::bench {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* manifest_format = "belay-bench-slurm";
constexpr int manifest_version = 1;

std::string trim(std::string s) {
  while (!s.empty() &&
         (s.back() == ' ' || s.back() == '\n' || s.back() == '\r' || s.back() == '\t'))
    s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
  return s.substr(i);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : s) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

bool parse_int(const std::string& s, long& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtol(s.c_str(), &end, 10);
  return errno == 0 && end && *end == '\0';
}

bool parse_double(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtod(s.c_str(), &end);
  return errno == 0 && end && *end == '\0' && std::isfinite(v);
}

// "12_3" -> {"12_3"}; "12_[4-6,9%2]" -> {"12_4", "12_5", "12_6", "12_9"}; a plain job id (not
// an array) -> {} (not ours to read).
std::vector<std::string> expand_task_ids(const std::string& id) {
  const auto us = id.find('_');
  if (us == std::string::npos || us == 0) return {};
  const std::string job = id.substr(0, us);
  std::string rest = id.substr(us + 1);
  // sacct also lists the steps of a task (12_3.batch) unless -X; they are not tasks.
  if (rest.find('.') != std::string::npos) return {};
  long v = 0;
  if (rest.front() != '[') {
    if (!parse_int(rest, v)) return {};
    return {job + "_" + std::to_string(v)};
  }
  if (rest.back() != ']') return {};
  rest = rest.substr(1, rest.size() - 2);
  rest = rest.substr(0, rest.find('%'));
  std::vector<std::string> out;
  for (const auto& part : split(rest, ',')) {
    const auto dash = part.find('-');
    long a = 0, b = 0;
    if (dash == std::string::npos) {
      if (!parse_int(part, a)) continue;
      b = a;
    } else if (!parse_int(part.substr(0, dash), a) || !parse_int(part.substr(dash + 1), b)) {
      continue;
    }
    for (long k = a; k <= b && k - a < 1000000; ++k) out.push_back(job + "_" + std::to_string(k));
  }
  return out;
}

// Task id -> index of the latest submission that holds it.
std::map<int, std::size_t> latest_submission(const SlurmSweep& s) {
  std::map<int, std::size_t> m;
  for (std::size_t k = 0; k < s.submissions.size(); ++k)
    for (int t : s.submissions[k].tasks) m[t] = k;
  return m;
}

}  // namespace

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                        "0123456789_-./=:+,") == std::string::npos)
    return s;
  std::string r = "'";
  for (char c : s) r += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return r + "'";
}

// ---- the manifest ----

void write_manifest(const fs::path& file, const SlurmSweep& s) {
  json runs = json::array();
  for (const Run& r : s.sweep.runs) {
    json sets = json::array();
    for (const auto& a : r.sets) sets.push_back(a.text);
    runs.push_back({{"index", r.index},
                    {"problem", r.problem},
                    {"size_name", r.size_name},
                    {"size", r.size},
                    {"transcription", r.transcription},
                    {"integrator", r.integrator},
                    {"solver", r.solver},
                    {"repeat", r.repeat},
                    {"config", r.config.string()},
                    {"sets", sets},
                    {"time_limit", r.time_limit},
                    {"label", r.label},
                    {"slug", r.slug}});
  }
  json problems = json::array();
  for (const auto& p : s.sweep.problems)
    problems.push_back({{"name", p.name},
                        {"config", p.config},
                        {"size_name", p.size_name},
                        {"size_key", p.size_key}});
  json subs = json::array();
  for (const auto& b : s.submissions)
    subs.push_back({{"job", b.job},
                    {"tasks", b.tasks},
                    {"time_minutes", b.time_minutes},
                    {"submitted", b.submitted}});
  const json j = {{"format", manifest_format}, {"version", manifest_version},
                  {"title", s.title},          {"sweep", s.sweep.file.string()},
                  {"out", s.out.string()},     {"time_limit", s.sweep.time_limit},
                  {"repeat", s.sweep.repeat},  {"notes", s.sweep.notes},
                  {"problems", problems},      {"runs", runs},
                  {"submissions", subs}};
  // Written whole to a new file, then renamed: a reader never sees half of it.
  const fs::path tmp = file.string() + ".new";
  {
    std::ofstream os(tmp);
    if (!os) throw std::runtime_error("cannot write " + tmp.string());
    os << j.dump(1) << "\n";
    if (!os) throw std::runtime_error("error while writing " + tmp.string());
  }
  fs::rename(tmp, file);
}

SlurmSweep read_manifest(const fs::path& file) {
  std::ifstream is(file);
  if (!is)
    throw std::runtime_error(file.string() +
                             ": cannot open (is it the output directory of belay bench --slurm?)");
  json j;
  try {
    j = json::parse(is);
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": not JSON: " + e.what());
  }
  if (!j.is_object() || j.value("format", std::string()) != manifest_format)
    throw std::runtime_error(file.string() + ": not a belay bench Slurm manifest");
  if (j.value("version", 0) != manifest_version)
    throw std::runtime_error(
        fmt::format("{}: version {} of the manifest, this belay reads version {}", file.string(),
                    j.value("version", 0), manifest_version));
  SlurmSweep s;
  try {
    s.title = j.at("title").get<std::string>();
    s.sweep.file = j.at("sweep").get<std::string>();
    s.out = j.at("out").get<std::string>();
    s.sweep.time_limit = j.at("time_limit").get<double>();
    s.sweep.repeat = j.at("repeat").get<int>();
    s.sweep.notes = j.at("notes").get<std::vector<std::string>>();
    for (const auto& p : j.at("problems"))
      s.sweep.problems.push_back(
          {p.at("name").get<std::string>(), p.at("config").get<std::string>(),
           p.at("size_name").get<std::string>(), p.at("size_key").get<std::string>()});
    for (const auto& r : j.at("runs")) {
      Run u;
      u.index = r.at("index").get<int>();
      u.problem = r.at("problem").get<std::string>();
      u.size_name = r.at("size_name").get<std::string>();
      u.size = r.at("size").get<std::string>();
      u.transcription = r.at("transcription").get<std::string>();
      u.integrator = r.at("integrator").get<std::string>();
      u.solver = r.at("solver").get<std::string>();
      u.repeat = r.at("repeat").get<int>();
      u.config = r.at("config").get<std::string>();
      for (const auto& t : r.at("sets")) u.sets.push_back({t.get<std::string>(), {}});
      u.time_limit = r.at("time_limit").get<double>();
      u.label = r.at("label").get<std::string>();
      u.slug = r.at("slug").get<std::string>();
      if (u.index != static_cast<int>(s.sweep.runs.size()))
        throw std::runtime_error(
            fmt::format("runs[{}] has index {}", s.sweep.runs.size(), u.index));
      if (u.slug.empty() || u.slug.find('/') != std::string::npos || u.slug == "." ||
          u.slug == "..")
        throw std::runtime_error(fmt::format("runs[{}] has a bad slug '{}'", u.index, u.slug));
      s.sweep.runs.push_back(std::move(u));
    }
    for (const auto& b : j.at("submissions")) {
      Submission sub;
      sub.job = b.at("job").get<std::string>();
      sub.tasks = b.at("tasks").get<std::vector<int>>();
      sub.time_minutes = b.at("time_minutes").get<int>();
      sub.submitted = b.at("submitted").get<std::string>();
      for (int t : sub.tasks)
        if (t < 0 || t >= static_cast<int>(s.sweep.runs.size()))
          throw std::runtime_error(fmt::format("job {} has task {}, the sweep has {} runs", sub.job,
                                               t, s.sweep.runs.size()));
      s.submissions.push_back(std::move(sub));
    }
  } catch (const json::exception& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(file.string() + ": " + e.what());
  }
  return s;
}

// ---- submitting ----

int slurm_minutes(double seconds) {
  return std::max(1, static_cast<int>(std::ceil(seconds / 60 - 1e-9)));
}

std::string array_spec(std::vector<int> tasks, int max_at_once) {
  std::sort(tasks.begin(), tasks.end());
  tasks.erase(std::unique(tasks.begin(), tasks.end()), tasks.end());
  std::string r;
  for (std::size_t i = 0; i < tasks.size();) {
    std::size_t j = i;
    while (j + 1 < tasks.size() && tasks[j + 1] == tasks[j] + 1) ++j;
    r += (r.empty() ? "" : ",") + std::to_string(tasks[i]);
    if (j > i) r += "-" + std::to_string(tasks[j]);
    i = j + 1;
  }
  if (max_at_once > 0) r += "%" + std::to_string(max_at_once);
  return r;
}

std::string job_script(const SlurmSweep& s, const std::vector<int>& tasks, const fs::path& exe,
                       int time_minutes) {
  std::string cases;
  for (int t : tasks) {
    const Run& r = s.sweep.runs.at(static_cast<std::size_t>(t));
    const fs::path dir = s.out / "runs" / r.slug;
    // Below Slurm's limit the run stops at its own, as in a local sweep; at it, Slurm stops it.
    const bool own_limit = r.time_limit < 60.0 * time_minutes;
    std::string cmd;
    for (const auto& a : solve_command(exe.string(), r, dir))
      cmd += (cmd.empty() ? "" : " ") + shell_quote(a);
    cases += fmt::format("  {})  # {}\n    run={}; limit={:g}\n    set -- {} ;;\n", t, r.label,
                         shell_quote(dir.string()), own_limit ? r.time_limit : 0.0, cmd);
  }
  return fmt::format(R"sh(#!/bin/bash
# Written by belay bench --slurm for {title}: task i of the job array runs run i of the sweep
# (slurm/runs.txt) in runs/<run>/ and writes runs/<run>/slurm.txt (job, node, start, end, exit
# code), so that belay bench --collect can tell how it ended after Slurm has forgotten the job.
set -u
case "${{SLURM_ARRAY_TASK_ID:-}}" in
{cases}  *) echo "belay bench: no run for array task ${{SLURM_ARRAY_TASK_ID:-(none)}}" >&2; exit 2 ;;
esac
marker="$run/slurm.txt"
mkdir -p "$run"
{{
  echo "job=${{SLURM_ARRAY_JOB_ID}}_${{SLURM_ARRAY_TASK_ID}}"
  echo "node=$(hostname)"
  echo "limit=$limit"
  echo "start=$(date +%s.%N)"
}} > "$marker"
# At its time limit or on scancel Slurm sends SIGTERM to every process of the task (SIGKILL
# KillWait s later); belay solve then writes its last iterate and exits. Noted here, so that
# its exit is not taken for an end of its own.
trap 'echo "terminated=1" >> "$marker"' TERM
if [ "$limit" != 0 ]; then
  # The local runner's semantics: SIGTERM at the limit, SIGKILL 5 s later.
  timeout -s TERM -k 5 "$limit" "$@" < /dev/null > "$run/log.txt" 2>&1
else
  "$@" < /dev/null > "$run/log.txt" 2>&1
fi
rc=$?
{{
  echo "end=$(date +%s.%N)"
  echo "exit=$rc"
}} >> "$marker"
exit $rc
)sh",
                     fmt::arg("title", s.title), fmt::arg("cases", cases));
}

std::vector<std::string> sbatch_argv(const SbatchOptions& o, const std::string& array,
                                     const fs::path& script, const fs::path& log_dir,
                                     const fs::path& work_dir) {
  std::vector<std::string> a = {"sbatch",
                                "--parsable",
                                "--job-name=" + o.job_name,
                                "--array=" + array,
                                "--time=" + std::to_string(o.time_minutes),
                                "--ntasks=1",
                                "--cpus-per-task=1",
                                "--output=" + (log_dir / "%A_%a.out").string(),
                                "--chdir=" + work_dir.string()};
  if (!o.partition.empty()) a.push_back("--partition=" + o.partition);
  if (!o.mem.empty()) a.push_back("--mem=" + o.mem);
  a.push_back(script.string());
  return a;
}

// ---- states ----

std::optional<double> parse_duration(const std::string& text) {
  std::string t = trim(text);
  long days = 0;
  if (const auto dash = t.find('-'); dash != std::string::npos) {
    if (!parse_int(t.substr(0, dash), days) || days < 0) return std::nullopt;
    t = t.substr(dash + 1);
  }
  const auto parts = split(t, ':');
  if (parts.size() < 2 || parts.size() > 3) return std::nullopt;
  double total = 0;
  for (const auto& p : parts) {
    long v = 0;
    if (!parse_int(p, v) || v < 0) return std::nullopt;
    total = 60 * total + static_cast<double>(v);
  }
  return total + 86400.0 * static_cast<double>(days);
}

namespace {
// The rows of sacct's or squeue's "|"-separated output: field 0 the task ids, field 1 the
// state; fill() reads the rest into the task's state and returns false to skip the row.
template <class Fill>
TaskStates parse_task_rows(const std::string& text, Fill&& fill) {
  TaskStates out;
  std::istringstream is(text);
  for (std::string line; std::getline(is, line);) {
    line = trim(line);
    if (line.empty()) continue;
    const auto f = split(line, '|');
    if (f.size() < 2) continue;
    TaskState st;
    if (!fill(f, st)) continue;
    for (const auto& id : expand_task_ids(trim(f[0]))) out[id] = st;
  }
  return out;
}
}  // namespace

TaskStates parse_sacct(const std::string& text) {
  return parse_task_rows(text, [](const auto& f, TaskState& st) {
    // "CANCELLED by 1000": the state is the first word.
    st.state = trim(f[1]).substr(0, trim(f[1]).find(' '));
    if (st.state.empty()) return false;
    if (f.size() >= 3) {
      long v = 0;
      if (parse_int(trim(f[2]).substr(0, trim(f[2]).find(':')), v))
        st.exit_code = static_cast<int>(v);
    }
    if (f.size() >= 4) st.elapsed = parse_duration(f[3]);
    return true;
  });
}

TaskStates parse_squeue(const std::string& text) {
  return parse_task_rows(text, [](const auto& f, TaskState& st) {
    st.state = trim(f[1]);
    if (st.state.empty()) return false;
    if (f.size() >= 3) st.elapsed = parse_duration(f[2]);
    return true;
  });
}

bool active_state(const std::string& s) {
  static const std::set<std::string> active = {
      "PENDING",   "RUNNING",     "CONFIGURING",  "COMPLETING", "SUSPENDED",
      "REQUEUED",  "REQUEUE_FED", "REQUEUE_HOLD", "RESIZING",   "SIGNALING",
      "STAGE_OUT", "STOPPED",     "RESV_DEL_HOLD"};
  return active.count(s) > 0;
}

TaskMarker read_marker(const fs::path& file) {
  TaskMarker m;
  std::ifstream is(file);
  if (!is) return m;
  m.present = true;
  for (std::string line; std::getline(is, line);) {
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq), value = trim(line.substr(eq + 1));
    double d = 0;
    long v = 0;
    if (key == "job")
      m.job = value;
    else if (key == "node")
      m.node = value;
    else if (key == "limit" && parse_double(value, d))
      m.limit = d;
    else if (key == "start" && parse_double(value, d))
      m.start = d;
    else if (key == "end" && parse_double(value, d))
      m.end = d;
    else if (key == "exit" && parse_int(value, v))
      m.exit_code = static_cast<int>(v);
    else if (key == "terminated")
      m.terminated = value == "1";
  }
  return m;
}

Record slurm_record(const Run& run, const fs::path& dir, const std::string& task,
                    const TaskMarker& marker_in, const std::optional<TaskState>& state,
                    int time_minutes) {
  using K = Outcome::Kind;
  // A marker of another task (an earlier submission) is not this task's.
  const TaskMarker marker = marker_in.present && marker_in.job == task ? marker_in : TaskMarker{};
  Outcome o;
  if (marker.start && marker.end)
    o.wall_time = std::max(0.0, *marker.end - *marker.start);
  else if (state && state->elapsed && !active_state(state->state))
    o.wall_time = *state->elapsed;  // killed before it could note its end
  const std::string word = state ? state->state : std::string();

  if (marker.exit_code && !marker.terminated && word != "OUT_OF_MEMORY") {
    // It ended by itself: read as a local run.
    const int rc = *marker.exit_code;
    if (marker.limit > 0 && (rc == 124 || (rc == 137 && o.wall_time >= marker.limit))) {
      o.kind = K::timeout;
    } else if (rc > 128 && rc <= 128 + 64 && rc != 130 && rc != 143) {
      // The shell's 128 + N of a child killed by signal N (130, 143: belay's own exit codes
      // after SIGINT, SIGTERM, with its result written).
      o.kind = K::crashed;
      o.signal = rc - 128;
    } else {
      o.kind = K::exited;
      o.exit_code = rc;
    }
    return read_record(run, o, dir);
  }

  std::string status = word;
  if (status.empty()) {
    // Slurm no longer knows the task: what the marker says.
    if (marker.terminated) {
      status = marker.start && marker.end && *marker.end - *marker.start >= 60.0 * time_minutes - 10
                   ? "TIMEOUT"
                   : "CANCELLED";
    } else if (marker.start) {
      status = "ended without an exit marker (Slurm no longer knows the task)";
    } else {
      o.kind = K::not_run;
      return read_record(run, o, dir);
    }
  } else if (status == "COMPLETED" && !marker.exit_code) {
    status += " without an exit marker";
  }
  if (status == "TIMEOUT") {
    o.kind = K::timeout;
    Record r = read_record(run, o, dir);
    r.status = "TIMEOUT";
    return r;
  }
  o.kind = K::scheduler;
  if (active_state(status)) o.wall_time = 0;
  Record r = read_record(run, o, dir);
  r.status = status;
  return r;
}

std::vector<Record> slurm_records(const SlurmSweep& s, const TaskStates& states) {
  const auto latest = latest_submission(s);
  std::vector<Record> out;
  out.reserve(s.sweep.runs.size());
  for (const Run& r : s.sweep.runs) {
    const fs::path dir = s.out / "runs" / r.slug;
    const auto it = latest.find(r.index);
    if (it == latest.end()) {
      out.push_back(read_record(r, Outcome{}, dir));  // never submitted: not run
      continue;
    }
    const Submission& sub = s.submissions[it->second];
    const std::string task = sub.job + "_" + std::to_string(r.index);
    const auto st = states.find(task);
    out.push_back(
        slurm_record(r, dir, task, read_marker(dir / "slurm.txt"),
                     st == states.end() ? std::nullopt : std::optional<TaskState>(st->second),
                     sub.time_minutes));
  }
  return out;
}

// ---- the commands ----

std::string find_program(const std::string& name) {
  if (name.find('/') != std::string::npos) return access(name.c_str(), X_OK) == 0 ? name : "";
  const char* path = std::getenv("PATH");
  if (!path) return "";
  for (const auto& d : split(path, ':')) {
    const fs::path p = fs::path(d.empty() ? "." : d) / name;
    std::error_code ec;
    if (fs::is_regular_file(p, ec) && access(p.c_str(), X_OK) == 0) return p.string();
  }
  return "";
}

int run_capture(const std::vector<std::string>& argv, std::string& output, bool merge) {
  output.clear();
  int fds[2];
  if (pipe(fds) != 0) return -1;
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
  if (merge)
    posix_spawn_file_actions_adddup2(&fa, fds[1], 2);
  else
    posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addclose(&fa, fds[0]);
  posix_spawn_file_actions_addclose(&fa, fds[1]);
  pid_t pid = 0;
  const int err = posix_spawnp(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(fds[1]);
  if (err != 0) {
    close(fds[0]);
    output = std::string("cannot run ") + argv[0];
    return -1;
  }
  char buf[4096];
  for (;;) {
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n > 0) {
      output.append(buf, static_cast<std::size_t>(n));
    } else if (n < 0 && errno == EINTR) {
      continue;
    } else {
      break;
    }
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TaskStates query_states(const std::vector<std::string>& jobs, std::vector<std::string>& sources) {
  sources.clear();
  TaskStates states;
  if (jobs.empty()) return states;
  std::string list;
  for (const auto& j : jobs) list += (list.empty() ? "" : ",") + j;
  std::string out;
  // Without accounting (no slurmdbd) sacct fails ("accounting storage is disabled"); then the
  // controller's memory (squeue, MinJobAge) and the markers are all there is.
  if (!find_program("sacct").empty() &&
      run_capture({"sacct", "-j", list, "-X", "-n", "-P", "-o", "JobID,State,ExitCode,Elapsed"},
                  out, false) == 0) {
    states = parse_sacct(out);
    sources.emplace_back("sacct");
  }
  if (!find_program("squeue").empty()) {
    // One job at a time: squeue refuses a list with a job it has forgotten (MinJobAge).
    bool answered = false;
    for (const auto& job : jobs) {
      if (run_capture({"squeue", "-h", "-r", "-t", "all", "-j", job, "-o", "%i|%T|%M"}, out,
                      false) != 0)
        continue;
      answered = true;
      for (auto& [id, st] : parse_squeue(out)) {
        // squeue's word for what is still active; sacct's exit code for what ended.
        auto it = states.find(id);
        if (it == states.end() || active_state(st.state) || active_state(it->second.state))
          states[id] = st;
      }
    }
    if (answered) sources.emplace_back("squeue");
  }
  return states;
}

}  // namespace belay::app::bench
