# Tests of core/sym: one Catch2 executable per area, all registered with CTest
# under the prefix "sym_<area>:".
find_package(Threads REQUIRED)

belay_add_test(sym_expr SOURCES test_expr.cpp LIBS belay::sym)
belay_add_test(sym_sparsity SOURCES test_sparsity.cpp LIBS belay::sym)
belay_add_test(sym_function SOURCES test_function.cpp LIBS belay::sym)
belay_add_test(sym_derivatives SOURCES test_derivatives.cpp LIBS belay::sym)
belay_add_test(sym_rotations SOURCES test_rotations.cpp LIBS belay::sym)
belay_add_test(sym_pendulum SOURCES test_pendulum.cpp LIBS belay::sym)
belay_add_test(sym_errors SOURCES test_errors.cpp LIBS belay::sym)
belay_add_test(sym_threads SOURCES test_threads.cpp LIBS belay::sym Threads::Threads)

belay_add_test(sym_parse SOURCES test_parse.cpp test_parse_limits.cpp LIBS belay::sym)
belay_add_test(sym_jit SOURCES test_jit.cpp LIBS belay::sym Threads::Threads)
