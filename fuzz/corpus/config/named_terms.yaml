# good.yaml with its terms named, in an order that is not alphabetical: the rows of "start" come
# before those of "goal", so a replay must keep the file's order to match the multipliers.
base: good.yaml
terms:
  start: {plugin: initial_state, options: {values: [0, 0, 0, 0]}}
  goal: {plugin: final_state, options: {values: [1, 3.141592653589793, 0, 0]}}
  effort: {plugin: regularization, options: {variables: [u], weight: 1.0, scale_by_dt: true, at: intervals}}
