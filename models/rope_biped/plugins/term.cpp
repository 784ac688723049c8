// The contact term plugins, one library per term (BELAY_TERM_CLASS / BELAY_TERM_NAME are set by
// CMake).
#include <belay/plugin/plugin.hpp>

#include "belay/models/contact_terms.hpp"

BELAY_PLUGIN(belay::ocp::Term, belay::models::BELAY_TERM_CLASS, .name = BELAY_TERM_NAME,
             .version = "1.0.0", .doc = belay::models::contact_term_doc(BELAY_TERM_NAME),
             .schema = &belay::models::BELAY_TERM_CLASS::schema)
