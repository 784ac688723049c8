# core/sym: symbolic expressions, compiled Functions and their exact sparse derivatives.
find_package(Threads REQUIRED)
belay_add_library(sym
  SOURCES
    src/node.cpp
    src/expr.cpp
    src/sparsity.cpp
    src/graph.cpp
    src/derivative.cpp
    src/compiler.cpp
    src/function.cpp
    src/codegen.cpp
    src/parse.cpp
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS Threads::Threads ${CMAKE_DL_LIBS})
# Eigen objects (VectorX of Expr, ...) cross this library's boundary: Eigen's alignment and
# allocator pinned (BELAY_EIGEN_DEFINITIONS, the top-level CMakeLists.txt).
target_compile_definitions(belay_sym PUBLIC ${BELAY_EIGEN_DEFINITIONS})
# The interpreter rounds a fused product-and-sum as the two operations (compiler.hpp), as the
# native code does (Function::jit builds with -ffp-contract=off): with -march=native GCC would
# otherwise contract it into an FMA, and the two would part in the last bit.
set_source_files_properties(src/compiler.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
