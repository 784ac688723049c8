# The inverse-dynamics rows in acceleration units: each torque row (and its bounds) divided by its
# joint's mass-matrix diagonal at the neutral configuration. The rope's spin about its own axis
# has 1e-4 kg m^2, so its under-actuation row is otherwise 1e4 times weaker than the others.
terms:
  underactuation: {options: {scaling: inertia}}
  leg_torques: {options: {scaling: inertia}}
  rope_pulls: {options: {scaling: inertia}}
