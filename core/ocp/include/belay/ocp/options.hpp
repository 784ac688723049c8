// belay::ocp options helpers — config options shared by term (and model) plugins.
//
//   placement  the "at" option of every term:  at: all | initial | final | intervals
//              | action:NAME[:MODIFIER]... | K (one node) | [first, last]
//              (modifiers: no_final — not the final node N; first — only the first node of each
//              run of consecutive nodes, e.g. a contact's touch-down; no_initial — not node 0)
//              (action:A,B — the nodes of any of several actions, e.g. both stances of a foot)
//              (node indices, inclusive; negatives count from the end, -1 = the final node N)
//   numbers    options that take a number or a list of numbers (a number is broadcast)
//   variables  names of states, controls, parameters or "dt" — or vector bases ("q" for
//              q[0]..q[n-1]) — resolved against a Stage (or VariableSets) once the model is known,
//              with a config error located at the option when a name is unknown.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "belay/config/options.hpp"
#include "belay/config/schema.hpp"
#include "belay/ocp/term.hpp"
#include "belay/ocp/variables.hpp"

namespace belay::ocp {

// ---- placement ------------------------------------------------------------------------------

// The "at" option (type any: a string, an integer or a 2-list), with `default_at` (e.g. "all").
config::Option placement_option(const std::string& default_at = "all",
                                const std::string& name = "at");
// The Placement of a validated "at" option. Throws config::ConfigError located at the option
// for anything that is not one of the forms above.
Placement placement_from(const config::Options& options, std::string_view name = "at");
// The same from a document node (`key` is its key path, for errors).
Placement placement_from(const config::Node& node, std::string_view key);
// The text form of a placement, as accepted by placement_from ("all", "action:stance:no_final",
// "[0, -1]").
std::string placement_text(const Placement& placement);

// ---- numbers ----------------------------------------------------------------------------------

// An option of type any holding a number or a list of numbers (YAML reals: 1, -2.5, .inf, -.inf).
config::Option numbers_option(const std::string& name);
struct Numbers {
  std::vector<double> values;
  bool scalar = false;  // given as one number (to broadcast)
  // values broadcast to n entries; a ConfigError at `name` if neither a scalar nor of size n.
  std::vector<double> sized(std::size_t n, const config::Options& options, std::string_view name,
                            const std::string& what) const;
};
// Reads a number-or-list option; nullopt if it is absent (or null). A ConfigError at the option
// (or at the bad item) for anything else.
std::optional<Numbers> numbers_from(const config::Options& options, std::string_view name);
// Parses one YAML scalar as a number: integers, reals, .inf / -.inf / inf / -inf, .nan. Unquoted
// only.
std::optional<double> parse_number(const config::Node& node);

// ---- variables --------------------------------------------------------------------------------

// One scalar variable of a stage.
struct StageVariable {
  enum class Kind { state, control, parameter, dt };
  Kind kind = Kind::state;
  int index = 0;     // in its set (0 for dt)
  std::string name;  // the component's name ("q[1]", "dt")
};

// What a name list may refer to.
struct VariableKinds {
  bool states = true, controls = true, parameters = true, dt = true;
};

// The sets names are resolved against (any may be null: then it has no names).
struct VariableSets {
  const VariableSet* states = nullptr;
  const VariableSet* controls = nullptr;
  const VariableSet* parameters = nullptr;
  static VariableSets of(const Stage& stage) {
    return {stage.states, stage.controls, stage.parameters};
  }
};

// Every name in order, a vector base expanded to its components (q -> q[0], q[1], ...): states
// first, then controls, then parameters, then "dt". An unknown name (or one of a kind that is
// not allowed) throws options.error(key, "unknown variable 'foo'; known: ...").
std::vector<StageVariable> resolve_variables(const std::vector<std::string>& names,
                                             const VariableSets& sets,
                                             const config::Options& options, std::string_view key,
                                             VariableKinds allowed = {});
inline std::vector<StageVariable> resolve_variables(const std::vector<std::string>& names,
                                                    const Stage& stage,
                                                    const config::Options& options,
                                                    std::string_view key,
                                                    VariableKinds allowed = {}) {
  return resolve_variables(names, VariableSets::of(stage), options, key, allowed);
}
// The same for one name (possibly a vector base); nullopt if unknown (no error).
std::optional<std::vector<StageVariable>> find_variable(std::string_view name,
                                                        const VariableSets& sets,
                                                        VariableKinds allowed = {});
// The known names of the allowed kinds, "q1, q2, u, dt", for error messages.
std::string known_variables(const VariableSets& sets, VariableKinds allowed = {});

// A variable's expression on a stage. Controls (and dt) do not exist on a stage without controls
// (the final node): check available() first.
bool available(const Stage& stage, const StageVariable& v);
sym::Expr stage_value(const Stage& stage, const StageVariable& v);

}  // namespace belay::ocp
