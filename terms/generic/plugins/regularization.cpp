// The "regularization" term plugin.
#include <belay/plugin/plugin.hpp>

#include "belay/terms/generic.hpp"

BELAY_PLUGIN(belay::ocp::Term, belay::terms::Regularization, .name = "regularization",
             .version = "1.0.0",
             .doc = "Cost sum weight*v^2 over named variables (usually controls)",
             .schema = &belay::terms::Regularization::schema)
