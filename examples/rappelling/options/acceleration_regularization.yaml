# 1e-2 |a|^2 at every interval (a: the generalized accelerations, the controls of the dynamics).
# The paper's cost sees the controls only through v_{k+1} = v_k + dt a_k: its curvature along
# them is about dt^2 = 1e-4, and 84 of the short jump's 682 directions are that flat
# (docs/rappelling.md, "The stall, measured on the short jump"). Ipopt's Newton steps then grow
# along them until the line search cuts them to nothing. This term makes the controls strongly
# convex.
terms:
  acceleration_regularization:
    plugin: regularization
    options: {variables: [a], weight: 1.0e-2, at: intervals}
