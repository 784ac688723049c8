belay_add_test(test_nlp
  SOURCES
    test_structure.cpp
    test_violation.cpp
    test_timed_problem.cpp
    test_derivative_check.cpp
    test_stage_structure.cpp
    test_fingerprint.cpp
    test_options.cpp
    test_threads.cpp
    test_control_fit.cpp
  LIBS belay::nlp)
