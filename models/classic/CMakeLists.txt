# models/classic: the benchmark models B1-B4 (library belay::classic_models) and one "model"
# plugin per model.
belay_add_library(classic_models
  SOURCES src/classic.cpp
  PUBLIC_DEPS belay::ocp belay::config)
foreach(model cart_pole van_der_pol brachistochrone hanging_chain)
  belay_add_plugin(belay_model_${model} SOURCES plugins/${model}.cpp LIBS belay::classic_models)
endforeach()
