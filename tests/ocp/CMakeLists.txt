belay_add_test(ocp_core SOURCES test_variables.cpp test_horizon.cpp test_problem.cpp test_visual.cpp
  LIBS belay::ocp)
belay_add_test(ocp_staged SOURCES test_staged.cpp LIBS belay::nlp)
