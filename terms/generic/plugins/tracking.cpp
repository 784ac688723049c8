// The "tracking" term plugin.
#include <belay/plugin/plugin.hpp>

#include "belay/terms/generic.hpp"

BELAY_PLUGIN(
    belay::ocp::Term, belay::terms::Tracking, .name = "tracking", .version = "1.0.0",
    .doc =
        "Cost sum weight*(v - reference)^2 over named components; constant or per-node reference",
    .schema = &belay::terms::Tracking::schema)
