# bench_stageqp: factor and solve time per call of the Riccati KKT solver on the jump's, B4's
# chain and B1's cart-pole shapes, the dense solver beside it where small. Prints a markdown
# table; `bench_stageqp --quick` for a short run. Measures only, asserts no timings.
add_executable(bench_stageqp bench_stageqp.cpp)
target_link_libraries(bench_stageqp PRIVATE belay::stageqp belay_warnings)
# small_gemm.hpp (stageqp's internal products): the table says which the run used.
target_include_directories(bench_stageqp PRIVATE ${PROJECT_SOURCE_DIR}/core/stageqp/src)
