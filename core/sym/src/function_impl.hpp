// Internal: the state behind a Function, shared by function.cpp and codegen.cpp.
#pragma once

#include <memory>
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

  std::string where() const { return "sym::Function '" + name + "'"; }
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
