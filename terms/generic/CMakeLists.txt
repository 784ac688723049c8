# terms/generic: cost and constraint terms (library belay::terms) and one "term" plugin per term.
belay_add_library(terms
  SOURCES src/common.cpp src/bounds.cpp src/state_value.cpp src/quadratic.cpp src/min_time.cpp src/expression.cpp
  PUBLIC_DEPS belay::ocp belay::config)
belay_add_plugin(belay_term_bounds SOURCES plugins/bounds.cpp LIBS belay::terms)
belay_add_plugin(belay_term_initial_state SOURCES plugins/initial_state.cpp LIBS belay::terms)
belay_add_plugin(belay_term_final_state SOURCES plugins/final_state.cpp LIBS belay::terms)
belay_add_plugin(belay_term_tracking SOURCES plugins/tracking.cpp LIBS belay::terms)
belay_add_plugin(belay_term_regularization SOURCES plugins/regularization.cpp LIBS belay::terms)
belay_add_plugin(belay_term_min_time SOURCES plugins/min_time.cpp LIBS belay::terms)
belay_add_plugin(belay_term_expression SOURCES plugins/expression.cpp LIBS belay::terms)
