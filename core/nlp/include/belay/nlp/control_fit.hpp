// belay::nlp::fit_controls — an initial guess whose controls agree with its states.
//
// A guess written by hand gives the states of every node (a posture held, a line between two
// postures) and some constant controls. Then the rows that tie the controls to the states (the
// dynamics from node k to k+1, inverse-dynamics rows, contact forces) start far from zero, and
// an interior-point solver spends its first hundreds of iterations working that violation off
// with short steps. This fit keeps every state where the guess put it and chooses, stage by
// stage, the controls that violate the stage's rows least:
//
//     minimize over u_k   || miss(dynamics_k(x_k, u_k, x_{k+1}, p)) ||^2 + || miss(g_k(x_k, u_k,
//     p)) ||^2 subject to          the boxes of u_k
//
// where miss(r) is how far a row's value lies outside its bounds (zero inside; an equality's
// value minus its target). With the states fixed the stages do not couple, so each is a small
// dense least-squares problem, solved by Levenberg–Marquardt (damped Gauss–Newton) on the
// stage's Jacobian from the stage structure (stage_structure.hpp), with the step clipped into
// the boxes and taken only if it lowers that stage's sum. The damping makes each step the
// smallest change of u_k that achieves its decrease, so directions the rows do not see keep
// their guessed values.
//
// For a body hanging on a rope with its feet on a wall this gives, at each node held in the
// guessed posture, zero accelerations and the forces of a static equilibrium where one exists
// (a least-squares compromise where friction forbids one). Only the variables marked movable
// change (a transcription's time steps, for instance, are better held). With a margin the
// inequality rows are aimed at their interior.
#pragma once

#include <span>

namespace belay::nlp {

class Problem;

struct ControlFitOptions {
  int max_iterations = 50;  // Levenberg–Marquardt iterations per stage, at most
  // A stage stops when an accepted step lowers its sum of squares by less than this fraction.
  double relative_decrease = 1e-12;
  // Inequality rows are fitted into their bounds tightened by this fraction of their range (of
  // max(1, |bound|) for a one-sided row), so that the fitted guess lies inside them rather than
  // on them, where an interior-point method's first steps would be cut short. The report's
  // misses are always against the rows' own bounds.
  double margin = 0.0;
};

struct ControlFitReport {
  int stages = 0;       // stages with movable controls
  int iterations = 0;   // the most LM iterations any stage took
  int evaluations = 0;  // evaluations of the whole stage view (values and Jacobians)
  // The largest miss of any row (dynamics and stage rows, unscaled) and the sum of squares of
  // the misses, at the guess and after the fit.
  double max_miss_before = 0, max_miss_after = 0;
  double sum_squares_before = 0, sum_squares_after = 0;
};

// Fits the movable entries of x (movable[j] != 0; entries that belong to no stage's u are
// never moved) as above, in place. Throws std::invalid_argument if the problem has no stage
// structure (saying why), if the sizes do not match, or if the guess itself cannot be
// evaluated (a non-finite row).
ControlFitReport fit_controls(Problem& problem, std::span<double> x,
                              std::span<const unsigned char> movable,
                              const ControlFitOptions& options = {});

}  // namespace belay::nlp
