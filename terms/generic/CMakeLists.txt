# terms/generic: cost and constraint terms (library belay::terms) and their "term" plugins, in one
# plugin library (one source file each).
belay_add_library(terms
  SOURCES src/common.cpp src/bounds.cpp src/state_value.cpp src/quadratic.cpp src/min_time.cpp src/expression.cpp
  PUBLIC_DEPS belay::ocp belay::config)
belay_add_plugin(belay_plugin_generic_terms
  SOURCES plugins/bounds.cpp plugins/initial_state.cpp plugins/final_state.cpp plugins/tracking.cpp
          plugins/regularization.cpp plugins/min_time.cpp plugins/expression.cpp
  LIBS belay::terms)
