# One time step per schedule span: the intervals of an action share their dt.
horizon: {dt_per_action: true}
