# The guess's controls fitted to its states before the solve (run/guess_fit.hpp): on every
# interval, the accelerations and forces that violate the continuity and stance rows least with
# every node held at x_init and dt at its guess, which is the hanging body's static equilibrium
# on the rope, feet on the wall, where friction allows one. The guess of rope_biped.md §6.4 (free
# fall, no forces) becomes a body held by the rope: the largest row miss falls from 0.62 to 0.05.
# The short jump then takes 51 Ipopt iterations instead of 179, at the same optimum; on the four
# full scenarios it changes the counts by less than the paths' noise and leads the jump and the
# climb to other local solutions (docs/rappelling.md, "A guess whose controls fit its states").
guess: {fit_controls: true}
