# A tiny regularization of the contact and rope forces: 1e-6 |F|^2 at every interval.
terms:
  force_regularization:
    plugin: regularization
    options: {variables: [F_left, F_right, F_rope], weight: 1.0e-6, at: intervals}
