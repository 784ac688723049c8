#include "runner.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <thread>

extern char** environ;

namespace belay::app::bench {

namespace {

using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t stop_signal = 0;
bool was_interrupted = false;

extern "C" void on_stop(int sig) {
  stop_signal = sig;
}

// The handlers of the signals that stop a sweep, for the time of one run_jobs().
class StopSignals {
 public:
  StopSignals() {
    stop_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop;
    sigemptyset(&sa.sa_mask);
    for (std::size_t i = 0; i < 3; ++i) sigaction(signals_[i], &sa, &old_[i]);
  }
  ~StopSignals() {
    for (std::size_t i = 0; i < 3; ++i) sigaction(signals_[i], &old_[i], nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  const int signals_[3] = {SIGINT, SIGTERM, SIGHUP};
  struct sigaction old_[3]{};
};

struct Running {
  std::size_t job;
  pid_t pid;
  Clock::time_point start, deadline;
  Clock::time_point term_sent{};
  bool terminating = false, killed = false, timed_out = false;
};

// Starts the job in a new process group (so that a kill reaches anything it starts), stdin from
// /dev/null, stdout and stderr to its log. Returns 0 or an errno.
int spawn(const Job& job, pid_t& pid) {
  std::vector<char*> argv;
  for (const auto& a : job.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawnattr_t attr;
  posix_spawn_file_actions_init(&fa);
  posix_spawnattr_init(&attr);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, job.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setpgroup(&attr, 0);
  posix_spawnattr_setflags(&attr,
                           POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  const char* path = job.executable.empty() ? argv[0] : job.executable.c_str();
  const int err = posix_spawn(&pid, path, &fa, &attr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  return err;
}

double seconds(Clock::duration d) {
  return std::chrono::duration<double>(d).count();
}

}  // namespace

bool interrupted() {
  return was_interrupted;
}

std::vector<Outcome> run_jobs(const std::vector<Job>& jobs, int parallel,
                              const std::function<void(std::size_t, const Outcome&)>& done) {
  using namespace std::chrono_literals;
  StopSignals guard;
  was_interrupted = false;
  std::vector<Outcome> out(jobs.size());
  std::vector<Running> running;
  std::size_t next = 0;
  // Between SIGTERM and SIGKILL: a belay solve stops at the end of its current iteration and
  // writes its last iterate (result.json) on SIGTERM; time for a long iteration and the write.
  const auto grace = 5s;
  while (next < jobs.size() || !running.empty()) {
    const bool stopping = stop_signal != 0;
    if (stopping) was_interrupted = true;
    while (!stopping && next < jobs.size() && static_cast<int>(running.size()) < parallel) {
      const Job& job = jobs[next];
      Running r{next, 0, Clock::now(), {}};
      r.deadline = r.start + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(job.time_limit));
      if (const int err = spawn(job, r.pid); err != 0) {
        std::ofstream(job.log) << "belay bench: cannot run " << job.argv[0] << ": "
                               << std::strerror(err) << "\n";
        out[next].kind = Outcome::Kind::not_started;
        done(next, out[next]);
      } else {
        running.push_back(r);
      }
      ++next;
    }
    const auto now = Clock::now();
    for (auto it = running.begin(); it != running.end();) {
      // Peek first (WNOWAIT): while the leader is a zombie its group id cannot be reused, so
      // whatever it left behind can still be killed safely.
      siginfo_t info{};
      info.si_pid = 0;
      if (waitid(P_PID, static_cast<id_t>(it->pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
          info.si_pid == it->pid) {
        if (it->terminating) ::kill(-it->pid, SIGKILL);
        int status = 0;
        while (waitpid(it->pid, &status, 0) < 0 && errno == EINTR) {
        }
        Outcome& o = out[it->job];
        o.wall_time = seconds(Clock::now() - it->start);
        if (it->timed_out) {
          o.kind = Outcome::Kind::timeout;
        } else if (stopping && it->terminating) {
          o.kind = Outcome::Kind::interrupted;
        } else if (WIFEXITED(status)) {
          o.kind = Outcome::Kind::exited;
          o.exit_code = WEXITSTATUS(status);
        } else {
          o.kind = Outcome::Kind::crashed;
          o.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
        }
        done(it->job, o);
        it = running.erase(it);
        continue;
      }
      if (!it->terminating && (stopping || now >= it->deadline)) {
        it->timed_out = !stopping;
        it->terminating = true;
        it->term_sent = now;
        ::kill(-it->pid, SIGTERM);
      } else if (it->terminating && !it->killed && now - it->term_sent >= grace) {
        it->killed = true;
        ::kill(-it->pid, SIGKILL);
      }
      ++it;
    }
    if (stopping)
      for (std::size_t j = next; j < jobs.size(); ++j) out[j].kind = Outcome::Kind::not_run;
    if (stopping) next = jobs.size();
    if (!running.empty()) std::this_thread::sleep_for(10ms);
  }
  return out;
}

}  // namespace belay::app::bench
