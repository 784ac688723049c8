// The "brachistochrone" model plugin.
#include <belay/plugin/plugin.hpp>

#include "belay/models/classic.hpp"

BELAY_PLUGIN(belay::ocp::Model, belay::models::Brachistochrone, .name = "brachistochrone",
             .version = "1.0.0", .doc = "B3 brachistochrone: states x y v, control theta",
             .schema = &belay::models::Brachistochrone::schema)
