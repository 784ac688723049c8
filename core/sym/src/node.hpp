// Internal: the expression node, its hash-consing table and the numeric kernels
// shared by constant folding and the virtual machine (so that folding a
// constant at trace time and computing it at run time give the same bits).
#pragma once

#include <atomic>
#include <cmath>
#include <cstdint>
#include <string>

#include "belay/sym/expr.hpp"

namespace belay::sym::detail {

struct Node {
  std::atomic<std::uint32_t> refcount;
  Op op;
  bool immortal;  // never freed, never counted (the common constants)
  bool unlinked;  // removed from the table while its last owner was releasing it
  std::uint64_t id;
  Node* dep[3];
  double value;             // Const
  const std::string* name;  // Symbol (owned)

  constexpr Node(double v, std::uint64_t node_id)
      : refcount(1),
        op(Op::Const),
        immortal(true),
        unlinked(false),
        id(node_id),
        dep{nullptr, nullptr, nullptr},
        value(v),
        name(nullptr) {}
  Node()
      : refcount(1),
        op(Op::Const),
        immortal(false),
        unlinked(false),
        id(0),
        dep{nullptr, nullptr, nullptr},
        value(0),
        name(nullptr) {}
};

inline void retain(Node* n) noexcept {
  if (!n->immortal) n->refcount.fetch_add(1, std::memory_order_relaxed);
}
void destroy(Node* n) noexcept;  // called when the count reached zero
inline void release(Node* n) noexcept {
  if (!n->immortal && n->refcount.fetch_sub(1, std::memory_order_acq_rel) == 1) destroy(n);
}

// The immortal constants 0, 1, -1, 2.
Node* zero_node() noexcept;
Node* one_node() noexcept;
Node* minus_one_node() noexcept;
Node* two_node() noexcept;

// Returns the unique node op(a, b, c) (new reference), creating it if needed.
// Does no simplification: callers (make) do that first.
Node* intern(Op op, Node* a, Node* b, Node* c);
// A constant node (new reference).
Node* intern_constant(double v);
// A new symbol (new reference).
Node* new_symbol(const std::string& name);
std::size_t live_count() noexcept;

inline bool is_const(const Node* n, double v) {
  return n->op == Op::Const && n->value == v;
}

// ---- numeric kernels ----
inline double sign_of(double x) {
  return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0);
}

inline double apply(Op op, double a, double b, double c) {
  switch (op) {
    case Op::Add:
      return a + b;
    case Op::Sub:
      return a - b;
    case Op::Mul:
      return a * b;
    case Op::Div:
      return a / b;
    case Op::Pow:
      return std::pow(a, b);
    case Op::Atan2:
      return std::atan2(a, b);
    case Op::Fmin:
      return std::fmin(a, b);
    case Op::Fmax:
      return std::fmax(a, b);
    case Op::Lt:
      return a < b ? 1.0 : 0.0;
    case Op::Le:
      return a <= b ? 1.0 : 0.0;
    case Op::Eq:
      return a == b ? 1.0 : 0.0;
    case Op::Ne:
      return a != b ? 1.0 : 0.0;
    case Op::And:
      return (a != 0 && b != 0) ? 1.0 : 0.0;
    case Op::Or:
      return (a != 0 || b != 0) ? 1.0 : 0.0;
    case Op::Neg:
      return -a;
    case Op::Sq:
      return a * a;
    case Op::Sqrt:
      return std::sqrt(a);
    case Op::Sin:
      return std::sin(a);
    case Op::Cos:
      return std::cos(a);
    case Op::Tan:
      return std::tan(a);
    case Op::Asin:
      return std::asin(a);
    case Op::Acos:
      return std::acos(a);
    case Op::Atan:
      return std::atan(a);
    case Op::Exp:
      return std::exp(a);
    case Op::Log:
      return std::log(a);
    case Op::Abs:
      return std::fabs(a);
    case Op::Tanh:
      return std::tanh(a);
    case Op::Sign:
      return sign_of(a);
    case Op::Not:
      return a == 0 ? 1.0 : 0.0;
    case Op::IfElse:
      return a != 0 ? b : c;
    case Op::Const:
    case Op::Symbol:
      break;
  }
  return 0.0;
}

inline bool is_commutative(Op op) {
  return op == Op::Add || op == Op::Mul || op == Op::Fmin || op == Op::Fmax || op == Op::Eq ||
         op == Op::Ne || op == Op::And || op == Op::Or;
}

}  // namespace belay::sym::detail
