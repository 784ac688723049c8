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
  PUBLIC_DEPS Eigen3::Eigen
  PRIVATE_DEPS Threads::Threads)
