// The model plugins rope_biped and floating_base (BELAY_MODEL_CLASS / BELAY_MODEL_NAME are set by
// CMake, one library each).
#include <belay/plugin/plugin.hpp>

#include "belay/models/floating_base.hpp"

BELAY_PLUGIN(belay::ocp::Model, belay::models::BELAY_MODEL_CLASS, .name = BELAY_MODEL_NAME,
             .version = "1.0.0", .doc = belay::models::model_doc(BELAY_MODEL_NAME),
             .schema = &belay::models::BELAY_MODEL_CLASS::schema)
