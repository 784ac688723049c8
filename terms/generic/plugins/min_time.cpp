// The "min_time" term plugin.
#include <belay/plugin/plugin.hpp>

#include "belay/terms/generic.hpp"

BELAY_PLUGIN(
    belay::ocp::Term, belay::terms::MinTime, .name = "min_time", .version = "1.0.0",
    .doc = "Cost weight*T: weight*dt at each interval node, or weight*T once for a free horizon",
    .schema = &belay::terms::MinTime::schema)
