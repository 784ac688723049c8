# core/nlp: the NLP seen by a solver (Problem), the backend interface (Solver) and helpers
# shared by backends and transcriptions (structure checks, violations, timing, derivative check).
belay_add_library(nlp
  SOURCES
    src/structure.cpp
    src/violation.cpp
    src/timed_problem.cpp
    src/derivative_check.cpp
    src/staged.cpp
    src/staged_view.cpp
    src/stage_structure.cpp
    src/fingerprint.cpp
    src/options.cpp
    src/option_table.cpp
    src/control_fit.cpp
  PUBLIC_DEPS belay::sym belay::config)
