// belay::ipopt — the Ipopt backend of nlp::Solver.
//
//   belay::ipopt::IpoptSolver solver({{"tol", 1e-8}, {"print_level", 0L}, {"mu_strategy",
//   "adaptive"}}); nlp::Result r = solver.solve(problem);
//
// Options are Ipopt's own (https://coin-or.github.io/Ipopt/OPTIONS.html), checked when they are
// set against the options this Ipopt registers: an unknown name, a value of the wrong type or out
// of range throws OptionError naming the option, with Ipopt's own message. Conversions: an
// integer is accepted for a real option, an integral real for an integer option, a bool for a
// yes/no option, and a string holding a number for a numeric option.
//
// Each solve builds a fresh IpoptApplication (no state carried between solves: the same problem
// solved twice takes the same iterations). No options file is read unless the option
// "option_file_name" names one. Ipopt's log (print_level, default 5) goes to stdout, or to the
// sink given by set_log_sink; "output_file" / "file_print_level" add a log file as in Ipopt.
//
// Warm start: given a Point with duals, the solve sets warm_start_init_point=yes (unless the
// options say otherwise) and starts from x, lambda = lam_g, z_L = max(0, -lam_x),
// z_U = max(0, lam_x) (nlp::Point's convention: grad f + J^T lam_g + lam_x = 0). A Point without
// duals (empty lam_g and lam_x) is a primal start only. Ipopt pushes a warm start away from the
// bounds by warm_start_bound_push / warm_start_mult_bound_push (1e-3 by default); set them and
// mu_init small (e.g. 1e-9, 1e-9, 1e-8) to restart from a solution in a few iterations.
//
// Result: status is Ipopt's ApplicationReturnStatus name ("Solve_Succeeded",
// "Solved_To_Acceptable_Level", "Infeasible_Problem_Detected", "Maximum_Iterations_Exceeded",
// ...); success for the first two, acceptable for the second. The solution is Ipopt's last
// iterate (also on failure; if Ipopt stops without finalizing, the last iterate seen by the
// intermediate callback, else the starting point, without duals). objective and
// constraint_violation (unscaled, max over bounds and constraints) are evaluated by belay at the
// returned x: Ipopt's own are those of its iterate before the projection onto the original bounds
// (honor_original_bounds), off by about bound_relax_factor (1e-8). dual_infeasibility is Ipopt's
// unscaled one at the last iterate. Ipopt 3.11 removes fixed variables (x_lb == x_ub) and returns
// 0 for their bound multipliers; belay sets them from stationarity, lam_x = -(grad f + J^T lam_g).
//
// The iteration callback gets the values of Ipopt's log line: iter, the unscaled objective,
// inf_pr (by default, inf_pr_output=original: the unscaled constraint violation) and inf_du (the
// scaled dual infeasibility); during restoration iterations those of the restoration problem.
// Returning false stops Ipopt with "User_Requested_Stop".
//
// Evaluations that return false are reported to Ipopt as failed (it shortens the step). An
// exception thrown by an evaluation or by the iteration callback stops the solve and is rethrown
// from solve(). A malformed problem (see nlp::check_structure) throws std::invalid_argument.
//
// Threads: one solve at a time per process (Ipopt 3.11 with MUMPS is not thread-safe).
#pragma once

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "belay/config/schema.hpp"
#include "belay/nlp/options.hpp"
#include "belay/nlp/solver.hpp"

namespace belay::ipopt {

// An option refused (unknown name, wrong type, value out of range, unreadable file): one
// type for every backend, so that nlp::set_options reports it at the option of a config.
using OptionError = nlp::OptionError;

// One option registered by Ipopt (for the plugin's option schema, which `belay plugins` lists).
struct OptionInfo {
  enum class Type { real, integer, string };
  std::string name;
  Type type = Type::string;
  std::string description;  // Ipopt's short description
  std::string category;     // Ipopt's registering category, e.g. "Termination"
  // real / integer: the bounds (infinite if none) and whether they are strict (reals only).
  double lower = 0, upper = 0;
  bool lower_strict = false, upper_strict = false;
  // string: the valid values ({"*"} for any string).
  std::vector<std::string> valid;
  nlp::OptionValue default_value;
};

// Every option this Ipopt registers, sorted by name.
[[nodiscard]] std::vector<OptionInfo> registered_options();

// The Ipopt version this was built against, e.g. "3.11.9".
[[nodiscard]] std::string version();

using LogSink = std::function<void(std::string_view text)>;

class IpoptSolver : public nlp::Solver {
 public:
  IpoptSolver() = default;
  // Sets each option (see set_option).
  explicit IpoptSolver(const nlp::OptionMap& options);

  std::string name() const override { return "ipopt"; }

  // The options of the "ipopt" plugin: every option this Ipopt registers (type, bounds, allowed
  // values, Ipopt's description and default), so that a wrong name or value is a config error at
  // its line; what a schema cannot express (strict bounds) Ipopt checks when it is set.
  static config::Schema schema();
  // What a config may give (nlp::ConfiguredSolver): numbers, strings, booleans for yes/no options.
  static constexpr nlp::ConfigOptionKinds config_kinds{.backend = "Ipopt",
                                                       .accepted = "a number or a string"};

  // Checks the option against Ipopt's registered options and stores it (converted to the option's
  // type); throws OptionError otherwise.
  void set_option(const std::string& name, const nlp::OptionValue& value);
  // The options set, converted.
  const nlp::OptionMap& options() const { return options_; }

  // Where Ipopt's log goes instead of stdout (null: stdout). Called from the solving thread.
  void set_log_sink(LogSink sink) { log_sink_ = std::move(sink); }

  nlp::Result solve(nlp::Problem& problem, const nlp::Point* warm_start = nullptr,
                    const nlp::IterationCallback& on_iteration = {}) override;

 private:
  nlp::OptionMap options_;
  LogSink log_sink_;
};

}  // namespace belay::ipopt
