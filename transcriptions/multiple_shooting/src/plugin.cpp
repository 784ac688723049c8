// Plugin "multiple_shooting" (kind "transcription"): belay::transcriptions::MultipleShooting.
#include <belay/plugin/plugin.hpp>

#include "belay/transcriptions/multiple_shooting.hpp"

BELAY_PLUGIN(belay::ocp::Transcription, belay::transcriptions::MultipleShooting,
             .name = "multiple_shooting", .version = "1.0.0",
             .doc = "Direct multiple shooting with a symbolic integrator")
