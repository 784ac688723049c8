# core/ocp: the optimal-control problem, independent of any transcription, and the
# plugin interfaces (Model, Term, Integrator, Transcription) defined over it.
belay_add_library(ocp
  SOURCES src/variables.cpp src/horizon.cpp src/term.cpp src/problem.cpp src/options.cpp
          src/integrator.cpp src/term_base.cpp src/visual.cpp
  PUBLIC_DEPS belay::nlp belay::sym belay::config)
