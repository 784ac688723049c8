// The "hanging_chain" model plugin.
#include <belay/plugin/plugin.hpp>

#include "belay/models/classic.hpp"

BELAY_PLUGIN(
    belay::ocp::Model, belay::models::HangingChain, .name = "hanging_chain", .version = "1.0.0",
    .doc = "B4 hanging chain of n masses: states p1..pn v1..vn pe (3 each), control u[0..2]",
    .schema = &belay::models::HangingChain::schema)
