// The run-time plugin: nlp_solver "ipopt". Its options are Ipopt's own, e.g. in a problem file
//
//   solver:
//     plugin: ipopt
//     options: {tol: 1.0e-8, max_iter: 500, mu_strategy: adaptive, print_level: 5}
//
// The schema lists every option this Ipopt registers (type, bounds, allowed values, Ipopt's
// description and default), so a wrong name or value is a config error at its line; what the
// schema cannot express (strict bounds) is checked by Ipopt when the solver is built and reported
// at the option too.
#include "belay/plugin/plugin.hpp"
#include "belay/ipopt/solver.hpp"
#include "belay/nlp/options.hpp"

BELAY_PLUGIN(belay::nlp::Solver, belay::nlp::ConfiguredSolver<belay::ipopt::IpoptSolver>,
             .kind = "nlp_solver", .name = "ipopt", .version = IPOPT_PLUGIN_VERSION,
             .doc = "Ipopt interior-point NLP solver (exact Hessian)",
             .schema = &belay::ipopt::IpoptSolver::schema)
