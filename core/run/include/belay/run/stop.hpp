// belay::run::SolveStop — ending a solve cleanly on SIGINT / SIGTERM or at a wall-time limit.
//
// While a SolveStop exists it owns the handlers of SIGINT and SIGTERM. The first of these signals
// only raises a flag; callback() (handed to nlp::Solver::solve as its IterationCallback, so the
// same for every backend) then returns false at the end of the current iteration, the backend
// returns its last iterate and multipliers, and the caller writes them. A second signal means
// "now": the default handler is restored and the signal raised again, so the process ends at once
// (exit status 128 + signal in a shell). A time limit (s of wall time from construction) stops
// the solve the same way with reason time_limit.
//
// Exit codes for a stopped solve (exit_code()): 130 for SIGINT, 143 for SIGTERM (128 + signal, as
// a shell reports a process killed by it), 124 for the time limit (as coreutils' timeout).
#pragma once

#include <chrono>
#include <csignal>
#include <string>

#include "belay/nlp/solver.hpp"

namespace belay::run {

class SolveStop {
 public:
  enum class Reason { none, interrupted, time_limit };
  static constexpr int time_limit_exit_code = 124;

  // time_limit <= 0: none. Installs the handlers; only one SolveStop may exist at a time
  // (std::logic_error otherwise).
  explicit SolveStop(double time_limit = 0);
  ~SolveStop();  // restores the handlers that were there before
  SolveStop(const SolveStop&) = delete;
  SolveStop& operator=(const SolveStop&) = delete;

  // Returns false (stop) once a signal came or the time limit passed; forwards to `next` (if any)
  // otherwise, so that a caller's own callback still sees every iteration.
  nlp::IterationCallback callback(nlp::IterationCallback next = {});

  // Why the solve was stopped (none while it runs unstopped). A signal wins over the time limit.
  Reason reason() const;
  int signal() const;  // SIGINT or SIGTERM once received, else 0
  // "interrupted", "time_limit" or "" (none): the status written into result.json.
  std::string status() const;
  // 128 + signal, time_limit_exit_code, or 0 when not stopped.
  int exit_code() const;

 private:
  std::chrono::steady_clock::time_point deadline_;
  bool has_deadline_ = false;
  bool deadline_hit_ = false;
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace belay::run
