// belay::ocp::Horizon and Schedule — how time is discretised, and which action
// (a named mode such as a contact set) is active on which intervals.
//
// Nodes are the N+1 points k = 0..N of N intervals; interval k joins nodes k
// and k+1 and carries the controls u_k. Time is one of
//   fixed         T given, dt_k = T/N;
//   free          T a bounded decision variable (parameter "T"), dt_k = T/N;
//   per_interval  dt_k a bounded control of every interval (appended to u as "dt"),
//                 so each action's duration, the sum of its dt's, is optimised.
//                 With dt_per_action the intervals of one schedule span share one length
//                 (rows dt_{k+1} = dt_k inside each span): the action's duration keeps its
//                 freedom, the N_a - 1 directions that only redistribute it are removed.
#pragma once

#include <string>
#include <vector>

namespace belay::ocp {

enum class TimeMode { fixed, free, per_interval };

struct Horizon {
  int intervals = 0;
  TimeMode mode = TimeMode::fixed;
  double T = 1.0;                                     // fixed: the horizon; free: the guess
  double T_min = 0.0, T_max = 0.0;                    // free
  double dt_min = 0.0, dt_max = 0.0, dt_guess = 0.0;  // per_interval
  bool dt_per_action = false;                         // per_interval, with a schedule

  int nodes() const { return intervals + 1; }
  // Throws std::invalid_argument on N < 1, T <= 0, T_min > T_max, dt bounds not positive, ...
  void validate() const;
};

// An action active on a run of consecutive intervals.
struct ActionSpan {
  std::string action;
  int first_interval = 0;
  int n_intervals = 0;
};

// The actions covering the horizon, in time order, as given (phases flattened).
class Schedule {
 public:
  void append(std::string action, int n_intervals);
  const std::vector<ActionSpan>& spans() const { return spans_; }
  int intervals() const;  // total covered
  bool empty() const { return spans_.empty(); }
  // Distinct action names, in order of first appearance.
  std::vector<std::string> actions() const;
  // Nodes at which an action is active: the first node of each of its intervals
  // and, if include_final and the action's last span ends at the final node N, node N.
  std::vector<int> nodes_of(const std::string& action, bool include_final, int n_intervals) const;
  // The action of interval k ("" if not covered).
  const std::string& action_at(int interval) const;

 private:
  std::vector<ActionSpan> spans_;
};

}  // namespace belay::ocp
