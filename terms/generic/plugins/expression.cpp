// The "expression" term plugin.
#include <belay/plugin/plugin.hpp>

#include "belay/terms/generic.hpp"

BELAY_PLUGIN(belay::ocp::Term, belay::terms::Expression, .name = "expression", .version = "1.0.0",
             .doc = "A cost or constraint given as a formula over named variables",
             .schema = &belay::terms::Expression::schema)
