// Expr handles and the simplifying constructor make().
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <utility>

#include "node.hpp"

namespace belay::sym {

using detail::Node;

int arity(Op op) {
  switch (op) {
    case Op::Const:
    case Op::Symbol:
      return 0;
    case Op::Add:
    case Op::Sub:
    case Op::Mul:
    case Op::Div:
    case Op::Pow:
    case Op::Atan2:
    case Op::Fmin:
    case Op::Fmax:
    case Op::Lt:
    case Op::Le:
    case Op::Eq:
    case Op::Ne:
    case Op::And:
    case Op::Or:
      return 2;
    case Op::IfElse:
      return 3;
    default:
      return 1;
  }
}

const char* op_name(Op op) {
  switch (op) {
    case Op::Const:
      return "const";
    case Op::Symbol:
      return "symbol";
    case Op::Add:
      return "add";
    case Op::Sub:
      return "sub";
    case Op::Mul:
      return "mul";
    case Op::Div:
      return "div";
    case Op::Pow:
      return "pow";
    case Op::Atan2:
      return "atan2";
    case Op::Fmin:
      return "fmin";
    case Op::Fmax:
      return "fmax";
    case Op::Lt:
      return "lt";
    case Op::Le:
      return "le";
    case Op::Eq:
      return "eq";
    case Op::Ne:
      return "ne";
    case Op::And:
      return "and";
    case Op::Or:
      return "or";
    case Op::Neg:
      return "neg";
    case Op::Sq:
      return "sq";
    case Op::Sqrt:
      return "sqrt";
    case Op::Sin:
      return "sin";
    case Op::Cos:
      return "cos";
    case Op::Tan:
      return "tan";
    case Op::Asin:
      return "asin";
    case Op::Acos:
      return "acos";
    case Op::Atan:
      return "atan";
    case Op::Exp:
      return "exp";
    case Op::Log:
      return "log";
    case Op::Abs:
      return "abs";
    case Op::Tanh:
      return "tanh";
    case Op::Sign:
      return "sign";
    case Op::Not:
      return "not";
    case Op::IfElse:
      return "if_else";
  }
  return "?";
}

// ---- handle ----
Expr::Expr() noexcept : node_(detail::zero_node()) {}
Expr::Expr(Node* node) noexcept : node_(node) {
  detail::retain(node_);
}
Expr::Expr(const Expr& other) noexcept : node_(other.node_) {
  detail::retain(node_);
}
Expr::Expr(Expr&& other) noexcept : node_(other.node_) {
  other.node_ = detail::zero_node();
}
Expr& Expr::operator=(const Expr& other) noexcept {
  detail::retain(other.node_);
  detail::release(node_);
  node_ = other.node_;
  return *this;
}
Expr& Expr::operator=(Expr&& other) noexcept {
  if (this != &other) {
    detail::release(node_);
    node_ = other.node_;
    other.node_ = detail::zero_node();
  }
  return *this;
}
Expr::~Expr() {
  detail::release(node_);
}

namespace {
// Adopts a node that already carries a reference for us.
Expr adopt(Node* n) {
  Expr e(n);
  detail::release(n);
  return e;
}
}  // namespace

Expr Expr::constant(double value) {
  return adopt(detail::intern_constant(value));
}
Expr Expr::symbol(const std::string& name) {
  return adopt(detail::new_symbol(name));
}

Op Expr::op() const noexcept {
  return node_->op;
}
bool Expr::is_zero() const noexcept {
  return detail::is_const(node_, 0.0);
}
bool Expr::is_one() const noexcept {
  return detail::is_const(node_, 1.0);
}
double Expr::value() const {
  if (node_->op != Op::Const)
    throw std::logic_error("sym::Expr::value(): '" + str() + "' is not a constant");
  return node_->value;
}
const std::string& Expr::name() const {
  if (node_->op != Op::Symbol)
    throw std::logic_error("sym::Expr::name(): '" + str() + "' is not a symbol");
  return *node_->name;
}
int Expr::n_deps() const noexcept {
  return arity(node_->op);
}
Expr Expr::dep(int i) const {
  if (i < 0 || i >= n_deps()) throw std::out_of_range("sym::Expr::dep: index out of range");
  return Expr(node_->dep[i]);
}
std::uint64_t Expr::id() const noexcept {
  return node_->id;
}

Expr::operator bool() const {
  if (node_->op != Op::Const) {
    throw std::logic_error("sym::Expr: cannot branch on the non-constant expression '" + str() +
                           "' at trace time; use if_else()");
  }
  return node_->value != 0.0;
}

Expr& Expr::operator+=(const Expr& b) {
  return *this = *this + b;
}
Expr& Expr::operator-=(const Expr& b) {
  return *this = *this - b;
}
Expr& Expr::operator*=(const Expr& b) {
  return *this = *this * b;
}
Expr& Expr::operator/=(const Expr& b) {
  return *this = *this / b;
}

// ---- printing ----
namespace {
// Prints at most `budget` nodes: shared subexpressions are printed again, so an
// unbounded print of a DAG can be exponentially long (and slow).
void print(std::ostream& os, const Node* n, int depth, int& budget) {
  if (depth > 64 || --budget < 0) {
    os << "...";
    return;
  }
  switch (n->op) {
    case Op::Const:
      os << n->value;
      return;
    case Op::Symbol:
      os << *n->name;
      return;
    default:
      break;
  }
  const char* infix = nullptr;
  switch (n->op) {
    case Op::Add:
      infix = "+";
      break;
    case Op::Sub:
      infix = "-";
      break;
    case Op::Mul:
      infix = "*";
      break;
    case Op::Div:
      infix = "/";
      break;
    case Op::Lt:
      infix = "<";
      break;
    case Op::Le:
      infix = "<=";
      break;
    case Op::Eq:
      infix = "==";
      break;
    case Op::Ne:
      infix = "!=";
      break;
    case Op::And:
      infix = "&&";
      break;
    case Op::Or:
      infix = "||";
      break;
    default:
      break;
  }
  if (infix) {
    os << '(';
    print(os, n->dep[0], depth + 1, budget);
    os << infix;
    print(os, n->dep[1], depth + 1, budget);
    os << ')';
    return;
  }
  if (n->op == Op::Neg) {
    os << "(-";
    print(os, n->dep[0], depth + 1, budget);
    os << ')';
    return;
  }
  os << op_name(n->op) << '(';
  for (int i = 0; i < arity(n->op); ++i) {
    if (i) os << ',';
    print(os, n->dep[i], depth + 1, budget);
  }
  os << ')';
}
}  // namespace

std::string Expr::str() const {
  std::ostringstream os;
  os.precision(17);
  int budget = 400;
  print(os, node_, 0, budget);
  return os.str();
}
std::ostream& operator<<(std::ostream& os, const Expr& e) {
  return os << e.str();
}

// ---- construction with simplification ----
namespace {
Expr node3(Op op, const Expr& a, const Expr& b, const Expr& c) {
  return adopt(detail::intern(op, a.node(), b.node(), c.node()));
}
bool is_c(const Expr& e, double v) {
  return detail::is_const(e.node(), v);
}
}  // namespace

Expr make(Op op, const Expr& a) {
  if (arity(op) != 1)
    throw std::invalid_argument(std::string("sym::make: ") + op_name(op) + " is not unary");
  Node* x = a.node();
  if (x->op == Op::Const) return Expr::constant(detail::apply(op, x->value, 0, 0));
  switch (op) {
    case Op::Neg:
      if (x->op == Op::Neg) return Expr(x->dep[0]);
      if (x->op == Op::Sub) return make(Op::Sub, Expr(x->dep[1]), Expr(x->dep[0]));
      break;
    case Op::Sq:
      if (x->op == Op::Neg || x->op == Op::Abs) return make(Op::Sq, Expr(x->dep[0]));
      break;
    case Op::Sqrt:
      if (x->op == Op::Sq) return make(Op::Abs, Expr(x->dep[0]));
      break;
    case Op::Abs:
      if (x->op == Op::Abs || x->op == Op::Sq || x->op == Op::Sqrt || x->op == Op::Exp) return a;
      if (x->op == Op::Neg) return make(Op::Abs, Expr(x->dep[0]));
      break;
    case Op::Sign:
      if (x->op == Op::Sign) return a;
      break;
    case Op::Log:
      if (x->op == Op::Exp) return Expr(x->dep[0]);
      break;
    default:
      break;
  }
  return adopt(detail::intern(op, x, nullptr, nullptr));
}

Expr make(Op op, const Expr& a0, const Expr& b0) {
  if (arity(op) != 2)
    throw std::invalid_argument(std::string("sym::make: ") + op_name(op) + " is not binary");
  Node* x = a0.node();
  Node* y = b0.node();
  const bool xc = x->op == Op::Const, yc = y->op == Op::Const;
  if (xc && yc) return Expr::constant(detail::apply(op, x->value, y->value, 0));
  const Expr& a = a0;
  const Expr& b = b0;
  switch (op) {
    case Op::Add:
      if (is_c(a, 0)) return b;
      if (is_c(b, 0)) return a;
      if (y->op == Op::Neg) return make(Op::Sub, a, Expr(y->dep[0]));
      if (x->op == Op::Neg) return make(Op::Sub, b, Expr(x->dep[0]));
      break;
    case Op::Sub:
      if (is_c(b, 0)) return a;
      if (is_c(a, 0)) return make(Op::Neg, b);
      if (x == y) return Expr();
      if (y->op == Op::Neg) return make(Op::Add, a, Expr(y->dep[0]));
      break;
    case Op::Mul:
      if (is_c(a, 0) || is_c(b, 0)) return Expr();
      if (is_c(a, 1)) return b;
      if (is_c(b, 1)) return a;
      if (is_c(a, -1)) return make(Op::Neg, b);
      if (is_c(b, -1)) return make(Op::Neg, a);
      if (x == y) return make(Op::Sq, a);
      if (x->op == Op::Neg && y->op == Op::Neg)
        return make(Op::Mul, Expr(x->dep[0]), Expr(y->dep[0]));
      break;
    case Op::Div:
      if (is_c(a, 0)) return Expr();
      if (is_c(b, 1)) return a;
      if (is_c(b, -1)) return make(Op::Neg, a);
      if (x == y) return Expr(1.0);
      break;
    case Op::Pow:
      if (yc) {
        const double p = y->value;
        if (p == 0) return Expr(1.0);
        if (p == 1) return a;
        if (p == 2) return make(Op::Sq, a);
        if (p == -1) return make(Op::Div, Expr(1.0), a);
      }
      break;
    case Op::Fmin:
    case Op::Fmax:
      if (x == y) return a;
      break;
    case Op::Lt:
    case Op::Ne:
      if (x == y) return Expr();
      break;
    case Op::Le:
    case Op::Eq:
      if (x == y) return Expr(1.0);
      break;
    case Op::And:
      if ((xc && x->value == 0) || (yc && y->value == 0)) return Expr();
      break;
    case Op::Or:
      if ((xc && x->value != 0) || (yc && y->value != 0)) return Expr(1.0);
      break;
    default:
      break;
  }
  // Canonical operand order for commutative operations, so that a+b and b+a share a node.
  if (detail::is_commutative(op) && x->id > y->id) std::swap(x, y);
  return adopt(detail::intern(op, x, y, nullptr));
}

Expr make(Op op, const Expr& c, const Expr& a, const Expr& b) {
  if (op != Op::IfElse)
    throw std::invalid_argument(std::string("sym::make: ") + op_name(op) + " is not ternary");
  if (c.is_constant()) return c.node()->value != 0 ? a : b;
  if (a.is_same(b)) return a;
  return node3(op, c, a, b);
}

// ---- symbols ----
VectorX symbols(const std::string& name, int n) {
  VectorX v(n);
  for (int i = 0; i < n; ++i) v[i] = Expr::symbol(name + "[" + std::to_string(i) + "]");
  return v;
}
MatrixX symbols(const std::string& name, int rows, int cols) {
  MatrixX m(rows, cols);
  for (int j = 0; j < cols; ++j)
    for (int i = 0; i < rows; ++i)
      m(i, j) = Expr::symbol(name + "[" + std::to_string(i) + "," + std::to_string(j) + "]");
  return m;
}

std::size_t live_nodes() {
  return detail::live_count();
}

}  // namespace belay::sym
