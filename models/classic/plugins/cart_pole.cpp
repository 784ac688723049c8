// The "cart_pole" model plugin.
#include <belay/plugin/plugin.hpp>

#include "belay/models/classic.hpp"

BELAY_PLUGIN(belay::ocp::Model, belay::models::CartPole, .name = "cart_pole", .version = "1.0.0",
             .doc = "B1 cart-pole swing-up (Kelly 2017): states q1 q2 dq1 dq2, control u",
             .schema = &belay::models::CartPole::schema)
