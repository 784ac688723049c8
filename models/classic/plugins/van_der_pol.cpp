// The "van_der_pol" model plugin.
#include <belay/plugin/plugin.hpp>

#include "belay/models/classic.hpp"

BELAY_PLUGIN(belay::ocp::Model, belay::models::VanDerPol, .name = "van_der_pol", .version = "1.0.0",
             .doc = "B2 Van der Pol oscillator: states x1 x2, control u",
             .schema = &belay::models::VanDerPol::schema)
