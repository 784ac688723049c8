# The boxes of docs/rope_biped.md §6.1 on nodes 1..N only: node 0 is fixed by the initial state,
# where q_r and the quaternion's w sit exactly on their boxes (docs/rope_biped.md §11.1). The
# model's URDF limits remain there.
terms:
  base_box: {options: {at: [1, -1]}}
  quaternion_box: {options: {at: [1, -1]}}
  leg_box: {options: {at: [1, -1]}}
  ball_box: {options: {at: [1, -1]}}
  rope_box: {options: {at: [1, -1]}}
  velocity_box: {options: {at: [1, -1]}}
