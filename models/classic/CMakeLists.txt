# models/classic: the benchmark models B1-B4 (library belay::classic_models) and their four
# "model" plugins, in one plugin library (one source file each).
belay_add_library(classic_models
  SOURCES src/classic.cpp
  PUBLIC_DEPS belay::ocp belay::config)
belay_add_plugin(belay_plugin_classic_models
  SOURCES plugins/cart_pole.cpp plugins/van_der_pol.cpp plugins/brachistochrone.cpp
          plugins/hanging_chain.cpp
  LIBS belay::classic_models)
