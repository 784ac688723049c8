// belay::run — will the NLP fit in memory? Estimated from the horizon and the model's sizes
// before anything is transcribed, so that a config asking for 10^9 intervals is refused at once
// (a config error at horizon.intervals) instead of growing until the machine swaps or the OOM
// killer ends it.
//
// The estimate is a lower bound, so that it never refuses a problem that would fit:
//   variables    (N + 1) nx + N nu (+ N with per-interval dt, + 1 with a free T)
//   constraints  N nx (the dynamics rows; terms only add to them)
//   Jacobian     2 N nx nonzeros (each dynamics row has its next state and at least one more)
//   bytes        bytes_per_variable * variables + bytes_per_constraint * constraints
//                + bytes_per_nonzero * Jacobian nonzeros
// where the per-item costs count the vectors every backend keeps (iterate, bounds, multipliers,
// Ipopt's step and work vectors; index pairs and values of the sparse matrices).
#pragma once

#include <cstdint>
#include <string>

#include "belay/ocp/horizon.hpp"

namespace belay::run {

inline constexpr double bytes_per_variable = 200;    // ~25 doubles
inline constexpr double bytes_per_constraint = 100;  // ~12 doubles
inline constexpr double bytes_per_nonzero = 32;      // value, row, column, a factor's share

struct NlpEstimate {
  double variables = 0, constraints = 0, jacobian_nonzeros = 0;
  double bytes = 0;
};

NlpEstimate estimate_nlp(const ocp::Horizon& horizon, int n_states, int n_controls);

// The memory this process may use: the physical memory (sysconf), or the cgroup's memory.max
// when that is lower (a container). 0 if neither can be read.
std::uint64_t machine_memory_bytes();

// "" if the NLP fits: fewer variables and rows than an int can count (the NLP interface's
// indices) and estimated bytes within `memory` (0: unknown, not checked). Otherwise why not, e.g.
// "the NLP would have about 6e+09 variables and need at least 1.2 TB, more than this machine's
// memory (7.6 GB)".
std::string nlp_too_large(const NlpEstimate& e, std::uint64_t memory);

// "12.3 GB" (powers of 1024).
std::string format_bytes(double bytes);

}  // namespace belay::run
