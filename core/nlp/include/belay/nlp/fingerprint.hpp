// belay::nlp::fingerprint — one number that changes when anything a solve depends on changes.
//
// A refactoring of a transcription or of the NLP assembly should leave every NLP bitwise the same;
// then every deterministic solve is the same, iteration by iteration. The fingerprint hashes
// (FNV-1a over raw bytes) the variable and row bounds (and so the sizes), the initial guess, both
// sparsity patterns, and f, grad f, g, the Jacobian values and the Lagrangian Hessian values at the
// guess and at two points near it (fixed pseudo-random steps of 1 % inside the bounds, fixed
// multipliers), so two builds can be compared by `belay check --json` (its "fingerprint").
#pragma once

#include <cstdint>
#include <string>

#include "belay/nlp/problem.hpp"

namespace belay::nlp {

std::uint64_t fingerprint(Problem& problem);
// The same as 16 hexadecimal digits.
std::string fingerprint_hex(Problem& problem);

}  // namespace belay::nlp
