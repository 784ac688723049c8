// belay::ocp::Term — the plugin interface of costs and constraints.
//
// A term is attached to a set of nodes (its Placement). The transcription
// traces it once on symbolic stage variables (a Stage) and then instantiates
// the compiled result at every node of its placement, so a term must not
// depend on the node index except through its stage parameters: numbers that
// may differ per node (a reference trajectory, a contact flag), declared by
// n_stage_params() and filled per node by stage_params().
//
// A term can contribute, at each of its nodes:
//   - a cost (a scalar; summed over the nodes),
//   - a running cost L(x, u), integrated over the node's interval by the
//     transcription's own quadrature (the integrator for multiple shooting),
//   - constraint rows lower <= g <= upper,
//   - box bounds on decision variables at that node.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "belay/ocp/horizon.hpp"
#include "belay/ocp/variables.hpp"
#include "belay/ocp/visual.hpp"
#include "belay/sym/expr.hpp"

namespace belay::ocp {

class Model;

// Which nodes a term acts on.
struct Placement {
  enum class Where { all, initial, final, range, action, intervals };
  Where where = Where::all;
  int first = 0;       // range: inclusive; negative counts from the end (-1 = the final node N)
  int last = -1;       // range: inclusive
  std::string action;  // action: the schedule's action name, or several: "L,D"
  bool include_final = true;  // action: also its final node N when it ends the horizon
  // action: only the first node of each run of consecutive nodes (":first"; for a contact, its
  // touch-down nodes), so that a row that a run's earlier nodes already imply is not repeated.
  bool first_of_run = false;
  // action: not node 0 (":no_initial"), which an initial-state term may already fix.
  bool skip_initial = false;

  static Placement make(Where w) {
    Placement p;
    p.where = w;
    return p;
  }
  static Placement all_nodes() { return make(Where::all); }
  static Placement initial() { return make(Where::initial); }
  static Placement final_node() { return make(Where::final); }
  static Placement intervals() { return make(Where::intervals); }  // nodes 0..N-1
  static Placement range(int first, int last) {
    Placement p = make(Where::range);
    p.first = first;
    p.last = last;
    return p;
  }
  static Placement of_action(std::string name, bool include_final = true) {
    Placement p = make(Where::action);
    p.action = std::move(name);
    p.include_final = include_final;
    return p;
  }
  // Node indices, increasing (":first" is applied before ":no_initial"). Throws
  // std::invalid_argument for a range outside
  // the horizon or an unknown action (naming the known ones).
  std::vector<int> resolve(int n_intervals, const Schedule& schedule) const;
  std::string str() const;
};

// The symbolic variables a term is traced on.
struct Stage {
  const Model* model = nullptr;
  const VariableSet* states = nullptr;
  const VariableSet* controls = nullptr;    // the model's controls (not dt)
  const VariableSet* parameters = nullptr;  // the problem's parameters ("T" if free)
  sym::VectorX x;                           // states at the node
  sym::VectorX u;       // controls of the interval that starts at the node (empty at node N)
  sym::Expr dt;         // that interval's length (0 at node N)
  sym::VectorX p;       // problem parameters
  sym::VectorX params;  // this term's stage parameters
  bool has_controls() const { return u.size() > 0; }
  // A variable by name: a state, a control, a parameter, or "dt". Throws
  // std::out_of_range listing the names if unknown.
  sym::Expr variable(std::string_view name) const;
};

struct Rows {
  sym::VectorX g;
  std::vector<double> lower, upper;
};

// A bound on one decision variable at the term's nodes.
struct Box {
  std::string variable;  // state or control name, or "dt"
  double lower;
  double upper;
};

struct TermOutput {
  bool has_cost = false;
  sym::Expr cost;
  bool has_running_cost = false;
  sym::Expr running_cost;
  Rows rows;  // empty g: none
};

class Term {
 public:
  static constexpr const char* plugin_interface = "belay::ocp::Term/2";
  static constexpr const char* plugin_kind = "term";

  virtual ~Term() = default;
  // The family name used in NLP size breakdowns, e.g. "tracking".
  virtual std::string family() const = 0;
  virtual const Placement& placement() const = 0;
  // Terms that read controls (or dt) are not placed on nodes without them (the final node).
  virtual bool needs_controls() const { return false; }
  virtual int n_stage_params() const { return 0; }
  virtual void stage_params(int /*node*/, std::span<double> /*values*/) const {}
  virtual TermOutput build(const Stage& stage) const = 0;
  virtual std::vector<Box> boxes() const { return {}; }
  // A term that keeps points on a plane (a wall, the ground) publishes it for viewers (see
  // visual.hpp; core/run writes it into result.json). nullopt by default.
  virtual std::optional<Surface> surface() const { return std::nullopt; }
};

}  // namespace belay::ocp
