// The "bounds" term plugin.
#include <belay/plugin/plugin.hpp>

#include "belay/terms/generic.hpp"

BELAY_PLUGIN(
    belay::ocp::Term, belay::terms::Bounds, .name = "bounds", .version = "1.0.0",
    .doc = "Box bounds lower <= v <= upper on named states, controls or dt at the term's nodes",
    .schema = &belay::terms::Bounds::schema)
