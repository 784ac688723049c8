// belay::terms — generic cost and constraint terms, usable from C++ directly and as "term"
// plugins (one plugin library per term, named as the term: bounds, initial_state, final_state,
// tracking, regularization, min_time, expression).
//
// Every term is an ocp::TermBase built from validated options (config::Options, see schema() of
// each class), keeps them, and reports anything wrong that can only be seen once the model is known
// (an unknown variable name, a vector of the wrong size) as a config::ConfigError located at the
// option, from build(). Variable names are components ("q1", "q[2]"), vector bases ("q" for
// q[0]..q[n-1]), parameters ("T") or "dt".
//
// Terms that read controls or dt are not applied where there are none: on a stage without
// controls (the final node) build() returns an empty output for them, and needs_controls() is
// true whenever that is known from the options alone (dt used, scale_by_dt, running costs).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "belay/config/options.hpp"
#include "belay/config/schema.hpp"
#include "belay/ocp/options.hpp"
#include "belay/ocp/term.hpp"
#include "belay/ocp/term_base.hpp"

namespace belay::terms {

// Names with values matched to them: one value per name (a vector base gets it on all its
// components), or for a single name `q` and k > 1 values, q[0]..q[k-1].
struct NamedValues {
  std::vector<std::string> names;
  std::vector<double> values;
};

// bounds: lower <= v <= upper on named variables (states, controls, parameters, dt) at the term's
// nodes, as Box bounds of the decision variables. Box::variable may be a vector base ("q"); the
// transcription expands it with VariableSet::indices().
class Bounds : public ocp::TermBase {
 public:
  explicit Bounds(const config::Options& options);
  static config::Schema schema();
  ocp::TermOutput build(const ocp::Stage& stage) const override;  // no cost/rows; checks the names
  std::vector<ocp::Box> boxes() const override { return boxes_; }

 private:
  std::vector<ocp::Box> boxes_;
  std::vector<std::string> names_;
};

// initial_state / final_state: the state at the node (default: the first / the last) equals
// `values` — a list (one per state, or per name of `variables`) or a map {name: value} — as
// equality rows x - value = 0 (mode equality) or Box bounds lower = upper = value (mode box).
class StateValue : public ocp::TermBase {
 public:
  enum class Which { initial, final };
  StateValue(Which which, const config::Options& options);
  static config::Schema schema(Which which);
  ocp::TermOutput build(const ocp::Stage& stage) const override;
  std::vector<ocp::Box> boxes() const override;

 private:
  bool box_ = false;
  bool positional_ = false;  // values over all states, in order
  bool scalar_ = false;      // positional: one number for every state
  NamedValues values_;
};

class InitialState : public StateValue {
 public:
  explicit InitialState(const config::Options& options) : StateValue(Which::initial, options) {}
  static config::Schema schema() { return StateValue::schema(Which::initial); }
};
class FinalState : public StateValue {
 public:
  explicit FinalState(const config::Options& options) : StateValue(Which::final, options) {}
  static config::Schema schema() { return StateValue::schema(Which::final); }
};

// tracking: sum_i weight_i (v_i - reference_i)^2 over the named components (variables, or the
// components of one model quantity); the reference a number, a list (one per component) or a
// list of rows, one per node 0..N (stage parameters).
// regularization: the same with reference 0 (default at: intervals).
// scale_by_dt multiplies by the interval's dt; running makes it a running cost integrated by the
// transcription. Both need controls.
class Quadratic : public ocp::TermBase {
 public:
  enum class Kind { tracking, regularization };
  Quadratic(Kind kind, const config::Options& options);
  static config::Schema schema(Kind kind);
  int n_stage_params() const override { return per_node_ ? row_size_ : 0; }
  void stage_params(int node, std::span<double> values) const override;
  ocp::TermOutput build(const ocp::Stage& stage) const override;

 private:
  bool components(const ocp::Stage& stage, std::vector<sym::Expr>& values,
                  std::vector<std::string>& names) const;
  std::vector<std::string> names_;
  std::string quantity_;  // instead of names_
  ocp::Numbers weight_;
  std::optional<ocp::Numbers> reference_;  // constant reference
  bool per_node_ = false;
  int row_size_ = 0;
  std::vector<std::vector<double>> rows_;  // per-node reference
  bool scale_by_dt_ = false, running_ = false;
};

class Tracking : public Quadratic {
 public:
  explicit Tracking(const config::Options& options) : Quadratic(Kind::tracking, options) {}
  static config::Schema schema() { return Quadratic::schema(Kind::tracking); }
};
class Regularization : public Quadratic {
 public:
  explicit Regularization(const config::Options& options)
      : Quadratic(Kind::regularization, options) {}
  static config::Schema schema() { return Quadratic::schema(Kind::regularization); }
};

// min_time: mode dt (default) — weight * dt at each node (default at: intervals), i.e.
// weight * sum of dt = weight * T for free and per-interval horizons; mode T — weight * T once
// (default at: initial; needs a free horizon, the parameter "T").
class MinTime : public ocp::TermBase {
 public:
  explicit MinTime(const config::Options& options);
  static config::Schema schema();
  ocp::TermOutput build(const ocp::Stage& stage) const override;

 private:
  double weight_ = 1.0;
  bool use_T_ = false;
};

// expression: a cost `weight * (formula)` (or a running cost) or a constraint
// lower <= formula <= upper (or == equals, or a comparison written in the formula:
// "x1 >= -0.25", "v^2 <= 2*g*y", "x == 1"), over states, controls, parameters, dt and the
// model's quantities ("energy", "com[2]"), parsed with sym::parse. pi and e are constants.
class Expression : public ocp::TermBase {
 public:
  explicit Expression(const config::Options& options);
  static config::Schema schema();
  ocp::TermOutput build(const ocp::Stage& stage) const override;
  // Names the formula uses, in order of first use.
  const std::vector<std::string>& names() const { return names_; }

 private:
  std::string key_;  // "cost" or "constraint"
  std::string formula_;
  bool is_cost_ = true, running_ = false;
  double weight_ = 1.0;
  double lower_ = 0, upper_ = 0;
  sym::Expr g_;                          // over placeholders_
  std::vector<sym::Expr> placeholders_;  // one symbol per name
  std::vector<std::string> names_;
};

}  // namespace belay::terms
