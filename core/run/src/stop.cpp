#include "belay/run/stop.hpp"

#include <signal.h>

#include <atomic>
#include <stdexcept>

namespace belay::run {

namespace {

volatile std::sig_atomic_t received = 0;  // the first SIGINT / SIGTERM, 0 before
std::atomic<bool> installed{false};

extern "C" void on_stop_signal(int sig) {
  if (received != 0) {
    // The second signal: end now, with the status the signal itself gives.
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    sigaction(sig, &dfl, nullptr);
    raise(sig);
    return;
  }
  received = sig;
}

}  // namespace

SolveStop::SolveStop(double time_limit) {
  if (installed.exchange(true)) throw std::logic_error("SolveStop: one already exists");
  received = 0;
  if (time_limit > 0) {
    has_deadline_ = true;
    deadline_ = std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                    std::chrono::duration<double>(time_limit));
  }
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // a read or write under way goes on after the first signal
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

SolveStop::~SolveStop() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
  installed = false;
}

nlp::IterationCallback SolveStop::callback(nlp::IterationCallback next) {
  return [this, next = std::move(next)](int it, double f, double pr, double du) {
    if (received != 0) return false;
    if (has_deadline_ && std::chrono::steady_clock::now() >= deadline_) {
      deadline_hit_ = true;
      return false;
    }
    return next ? next(it, f, pr, du) : true;
  };
}

SolveStop::Reason SolveStop::reason() const {
  if (received != 0) return Reason::interrupted;
  if (deadline_hit_) return Reason::time_limit;
  return Reason::none;
}

int SolveStop::signal() const {
  return received;
}

std::string SolveStop::status() const {
  switch (reason()) {
    case Reason::interrupted:
      return "interrupted";
    case Reason::time_limit:
      return "time_limit";
    case Reason::none:
      break;
  }
  return "";
}

int SolveStop::exit_code() const {
  switch (reason()) {
    case Reason::interrupted:
      return 128 + received;
    case Reason::time_limit:
      return time_limit_exit_code;
    case Reason::none:
      break;
  }
  return 0;
}

}  // namespace belay::run
