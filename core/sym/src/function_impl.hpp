// Internal: the state behind a Function, shared by function.cpp and codegen.cpp.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "belay/sym/function.hpp"
#include "compiler.hpp"

namespace belay::sym {

struct Function::Impl {
  std::string name;
  std::vector<std::string> in_names, out_names;
  std::vector<SparseExpr> in, out;
  detail::Program prog;
  // Native code (Function::jit): same calling convention as detail::run.
  using NativeFn = void (*)(const double* const*, double* const*, double*);
  NativeFn native = nullptr;
  std::shared_ptr<void> native_library;  // keeps the shared object loaded
  // A numeric Function: in/out hold only the patterns (their nonzeros are placeholders).
  std::shared_ptr<const NumericFunction> numeric;

  std::string where() const { return "sym::Function '" + name + "'"; }
  // Throws for an operation that needs the expressions of a numeric Function.
  void need_symbolic(const char* what) const {
    if (numeric)
      throw std::logic_error(where() + ": " + what +
                             " needs expressions, and this Function is numeric");
  }
  std::vector<detail::Node*> in_nodes(int i) const {
    std::vector<detail::Node*> v;
    for (const Expr& e : in[i].nonzeros) v.push_back(e.node());
    return v;
  }
  std::vector<detail::Node*> out_nodes(int i) const {
    std::vector<detail::Node*> v;
    for (const Expr& e : out[i].nonzeros) v.push_back(e.node());
    return v;
  }
};

}  // namespace belay::sym
