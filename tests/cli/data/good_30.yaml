# good.yaml on 30 intervals: a different NLP (154 variables), for `belay replay --against`.
base: good.yaml
horizon: {intervals: 30}
