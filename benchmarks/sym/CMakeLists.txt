# bench_sym: cost of a compiled floating-base inverse-dynamics Function and of
# its exact sparse Jacobian and Lagrangian Hessian. Prints a markdown table;
# `bench_sym --quick` for a short run. Measures only, asserts no timings.
add_executable(bench_sym bench_sym.cpp)
target_link_libraries(bench_sym PRIVATE belay::sym belay_warnings)
