// Plugin "trapezoidal" (kind "transcription"): belay::transcriptions::Trapezoidal.
#include <belay/plugin/plugin.hpp>

#include "belay/transcriptions/trapezoidal.hpp"

BELAY_PLUGIN(belay::ocp::Transcription, belay::transcriptions::Trapezoidal, .name = "trapezoidal",
             .version = "1.0.0",
             .doc = "Trapezoidal collocation (second order, no inner points), no integrator")
