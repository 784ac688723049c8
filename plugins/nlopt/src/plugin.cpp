// The run-time plugin: nlp_solver "nlopt", e.g. in a problem file
//
//   solver:
//     plugin: nlopt
//     options: {algorithm: slsqp, ftol_rel: 1.0e-12, maxeval: 2000}
//
// The schema is belay::nlopt::option_infos() (types, bounds, choices, defaults), so a wrong name or
// value is a config error at its line.
#include "belay/plugin/plugin.hpp"
#include "belay/nlopt/solver.hpp"
#include "belay/nlp/options.hpp"

BELAY_PLUGIN(belay::nlp::Solver, belay::nlp::ConfiguredSolver<belay::nlopt::NloptSolver>,
             .kind = "nlp_solver", .name = "nlopt", .version = NLOPT_PLUGIN_VERSION,
             .doc = "NLopt SLSQP / AUGLAG (dense, quasi-Newton; small problems)",
             .schema = &belay::nlopt::NloptSolver::schema)
