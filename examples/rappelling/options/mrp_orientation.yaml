# The base orientation as three numbers r[0..2] instead of the quaternion q[3..6] (the model's
# `orientation: mrp`, models/rope_biped floating_base.hpp): r = 4 x the orientation's modified
# Rodrigues parameters, the rotation vector up to third order. No direction of the state changes
# the quaternion's norm, so the quaternion box and the norm's drift go away; the joints keep their
# names q[7..16], and the state has 32 numbers instead of 33. The orientation cost tracks the
# model's quantity base_quaternion (the same quaternion, the same cost); the anchor's `q` stays a
# configuration in the URDF's layout.
#
# The initial state and guess below are rope_biped.yaml's x_init (jump, step, gap); the climb
# starts elsewhere: list mrp_orientation_climb.yaml after climb_improved.yaml instead.
model: {options: {orientation: mrp}}
guess:
  states:
    from: [0, 0, 0, 0, 0, 0, 0.15, 0, 0.5, 0.15, 0, 0.5, 0, 0.3, 0, 0.3,
           0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
terms:
  quaternion_box: null
  initial:
    options:
      values: [0, 0, 0, 0, 0, 0, 0.15, 0, 0.5, 0.15, 0, 0.5, 0, 0.3, 0, 0.3,
               0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
  orientation: {options: {variables: null, quantity: base_quaternion}}
