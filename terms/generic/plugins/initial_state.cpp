// The "initial_state" term plugin.
#include <belay/plugin/plugin.hpp>

#include "belay/terms/generic.hpp"

BELAY_PLUGIN(
    belay::ocp::Term, belay::terms::InitialState, .name = "initial_state", .version = "1.0.0",
    .doc = "The state at the initial node (or 'at') equals given values (rows or box bounds)",
    .schema = &belay::terms::InitialState::schema)
