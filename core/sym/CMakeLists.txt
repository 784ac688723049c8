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
# Eigen objects (VectorX of Expr, ...) cross this library's boundary: pin the alignment and the
# allocator so that code built with other -march flags allocates and frees alike. The alignment
# alone does not do it: with AVX Eigen still aligns its allocations to 32 bytes (its default
# alignment is the ideal one), by over-allocating with malloc and keeping the original pointer
# before the block; where 16 bytes suffice it calls malloc and free directly. Freeing one kind of
# block the other way corrupts the heap. Eigen's own allocator everywhere
# (EIGEN_MALLOC_ALREADY_ALIGNED=0) frees either kind (core/stageqp's x86-64-v3 build relies on it).
target_compile_definitions(belay_sym PUBLIC EIGEN_MAX_ALIGN_BYTES=16 EIGEN_MALLOC_ALREADY_ALIGNED=0)
# The interpreter rounds a fused product-and-sum as the two operations (compiler.hpp), as the
# native code does (Function::jit builds with -ffp-contract=off): with -march=native GCC would
# otherwise contract it into an FMA, and the two would part in the last bit.
set_source_files_properties(src/compiler.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
