// belay::sym::Expr — a scalar symbolic expression.
//
// An Expr is a handle to a node of one global expression DAG. Nodes are
// hash-consed: building the same operation on the same operands twice yields
// the same node, so common subexpressions are shared structurally and cost
// nothing to detect later. Constructors fold constants and apply the trivial
// identities (x*0 = 0, x*1 = x, x+0 = x, x-x = 0, --x = x, x/x = 1, ...), so
// code traced with zeros and ones in it (rotation matrices, sparse Jacobians)
// produces no dead arithmetic.
//
// Expr is an Eigen scalar (see the NumTraits specialisation at the end):
// numeric code templated on the scalar type — Eigen products, cross products,
// quaternions, rotation matrices — traces into expressions when instantiated
// with Expr. Code that branches on values (`if (x > 0)`) cannot be traced:
// comparisons return an Expr (1 or 0), and converting a non-constant Expr to
// bool throws. Use if_else() for branch-free selection instead.
//
// Thread safety: building expressions from several threads is safe (node
// creation is serialised internally); compiled Functions are the fast path
// and never touch Expr at evaluation time.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <type_traits>
#include <vector>

#include <Eigen/Core>

namespace belay::sym {

// Every operation a node can hold. Comparisons and logic yield 1.0 or 0.0.
enum class Op : std::uint8_t {
  Const,
  Symbol,
  // binary arithmetic
  Add,
  Sub,
  Mul,
  Div,
  Pow,
  Atan2,
  Fmin,
  Fmax,
  // comparisons and logic (binary)
  Lt,
  Le,
  Eq,
  Ne,
  And,
  Or,
  // unary
  Neg,
  Sq,
  Sqrt,
  Sin,
  Cos,
  Tan,
  Asin,
  Acos,
  Atan,
  Exp,
  Log,
  Abs,
  Tanh,
  Sign,
  Not,
  // ternary: if_else(c, a, b) = c != 0 ? a : b
  IfElse,
};

// Number of operands of an operation (0 for Const and Symbol).
int arity(Op op);
// Lower-case name of an operation, as in dumps ("add", "sin", ...).
const char* op_name(Op op);

namespace detail {
struct Node;
}

class Expr {
 public:
  // The constant 0 (what Eigen default-constructs).
  Expr() noexcept;
  // A constant. Implicit, from any arithmetic type, so that literals and
  // indices mix with expressions in templated code.
  template <typename T, typename = std::enable_if_t<std::is_arithmetic_v<T>>>
  Expr(T value) : Expr(constant(static_cast<double>(value))) {}  // NOLINT
  static Expr constant(double value);

  // A new free symbol. Two symbols are distinct even with the same name.
  static Expr symbol(const std::string& name);

  Expr(const Expr& other) noexcept;
  Expr(Expr&& other) noexcept;
  Expr& operator=(const Expr& other) noexcept;
  Expr& operator=(Expr&& other) noexcept;
  ~Expr();

  Op op() const noexcept;
  bool is_constant() const noexcept { return op() == Op::Const; }
  bool is_symbol() const noexcept { return op() == Op::Symbol; }
  bool is_zero() const noexcept;  // the constant 0
  bool is_one() const noexcept;   // the constant 1
  // Value of a constant; throws std::logic_error for anything else.
  double value() const;
  // Name of a symbol; throws std::logic_error for anything else.
  const std::string& name() const;
  // Operands (0..arity-1).
  int n_deps() const noexcept;
  Expr dep(int i) const;
  // Unique, increasing with creation; stable for the node's lifetime.
  std::uint64_t id() const noexcept;
  // Same node (structural identity, which hash-consing makes canonical).
  bool is_same(const Expr& other) const noexcept { return node_ == other.node_; }

  // Only constants convert to bool; anything else throws std::logic_error,
  // naming the expression: value-dependent branches cannot be traced.
  explicit operator bool() const;

  // Infix form, with shared subexpressions printed again (use Function::dump
  // for large expressions).
  std::string str() const;

  Expr& operator+=(const Expr& b);
  Expr& operator-=(const Expr& b);
  Expr& operator*=(const Expr& b);
  Expr& operator/=(const Expr& b);

  // Internal: wraps a node, taking a new reference.
  explicit Expr(detail::Node* node) noexcept;
  detail::Node* node() const noexcept { return node_; }

 private:
  detail::Node* node_;
};

// Builds the node op(a, b, c) with folding, identities and hash-consing.
Expr make(Op op, const Expr& a);
Expr make(Op op, const Expr& a, const Expr& b);
Expr make(Op op, const Expr& a, const Expr& b, const Expr& c);

inline Expr operator+(const Expr& a, const Expr& b) {
  return make(Op::Add, a, b);
}
inline Expr operator-(const Expr& a, const Expr& b) {
  return make(Op::Sub, a, b);
}
inline Expr operator*(const Expr& a, const Expr& b) {
  return make(Op::Mul, a, b);
}
inline Expr operator/(const Expr& a, const Expr& b) {
  return make(Op::Div, a, b);
}
inline Expr operator-(const Expr& a) {
  return make(Op::Neg, a);
}
inline Expr operator+(const Expr& a) {
  return a;
}

// Comparisons build expressions (1 or 0); they do not decide anything at trace time.
inline Expr operator<(const Expr& a, const Expr& b) {
  return make(Op::Lt, a, b);
}
inline Expr operator<=(const Expr& a, const Expr& b) {
  return make(Op::Le, a, b);
}
inline Expr operator>(const Expr& a, const Expr& b) {
  return make(Op::Lt, b, a);
}
inline Expr operator>=(const Expr& a, const Expr& b) {
  return make(Op::Le, b, a);
}
inline Expr operator==(const Expr& a, const Expr& b) {
  return make(Op::Eq, a, b);
}
inline Expr operator!=(const Expr& a, const Expr& b) {
  return make(Op::Ne, a, b);
}
// Logic on 0/1 expressions. Deliberately functions, not overloads of && || !:
// those would lose short-circuiting and make Eigen's own `bool || (a == b)`
// tests ambiguous.
inline Expr logic_and(const Expr& a, const Expr& b) {
  return make(Op::And, a, b);
}
inline Expr logic_or(const Expr& a, const Expr& b) {
  return make(Op::Or, a, b);
}
inline Expr logic_not(const Expr& a) {
  return make(Op::Not, a);
}

// Math functions, found by argument-dependent lookup from templated code
// (`using std::sin; sin(x)` works for double and Expr alike).
inline Expr sqrt(const Expr& a) {
  return make(Op::Sqrt, a);
}
inline Expr sin(const Expr& a) {
  return make(Op::Sin, a);
}
inline Expr cos(const Expr& a) {
  return make(Op::Cos, a);
}
inline Expr tan(const Expr& a) {
  return make(Op::Tan, a);
}
inline Expr asin(const Expr& a) {
  return make(Op::Asin, a);
}
inline Expr acos(const Expr& a) {
  return make(Op::Acos, a);
}
inline Expr atan(const Expr& a) {
  return make(Op::Atan, a);
}
inline Expr atan2(const Expr& y, const Expr& x) {
  return make(Op::Atan2, y, x);
}
inline Expr exp(const Expr& a) {
  return make(Op::Exp, a);
}
inline Expr log(const Expr& a) {
  return make(Op::Log, a);
}
inline Expr pow(const Expr& a, const Expr& b) {
  return make(Op::Pow, a, b);
}
inline Expr abs(const Expr& a) {
  return make(Op::Abs, a);
}
inline Expr fabs(const Expr& a) {
  return make(Op::Abs, a);
}
inline Expr fmin(const Expr& a, const Expr& b) {
  return make(Op::Fmin, a, b);
}
inline Expr fmax(const Expr& a, const Expr& b) {
  return make(Op::Fmax, a, b);
}
inline Expr tanh(const Expr& a) {
  return make(Op::Tanh, a);
}
inline Expr sign(const Expr& a) {
  return make(Op::Sign, a);
}
inline Expr sq(const Expr& a) {
  return make(Op::Sq, a);
}
// Branch-free selection: c != 0 ? a : b. Both branches are always evaluated.
inline Expr if_else(const Expr& c, const Expr& a, const Expr& b) {
  return make(Op::IfElse, c, a, b);
}

// Numeric twins, so templated code can call sq/sign/if_else for any scalar.
inline double sq(double a) {
  return a * a;
}
inline double sign(double a) {
  return a > 0 ? 1.0 : (a < 0 ? -1.0 : 0.0);
}
inline double if_else(double c, double a, double b) {
  return c != 0 ? a : b;
}

std::ostream& operator<<(std::ostream& os, const Expr& e);

// Dense matrices of expressions (Eigen, column-major).
template <int Rows, int Cols>
using Matrix = Eigen::Matrix<Expr, Rows, Cols>;
using MatrixX = Eigen::Matrix<Expr, Eigen::Dynamic, Eigen::Dynamic>;
using VectorX = Eigen::Matrix<Expr, Eigen::Dynamic, 1>;

// n fresh symbols named name[0] .. name[n-1].
VectorX symbols(const std::string& name, int n);
// rows x cols fresh symbols named name[r,c].
MatrixX symbols(const std::string& name, int rows, int cols);

// Number of live expression nodes (for tests of memory behaviour).
std::size_t live_nodes();

}  // namespace belay::sym

namespace Eigen {
template <>
struct NumTraits<belay::sym::Expr> : NumTraits<double> {
  using Real = belay::sym::Expr;
  using NonInteger = belay::sym::Expr;
  using Nested = belay::sym::Expr;
  using Literal = belay::sym::Expr;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1
  };
  static belay::sym::Expr epsilon() { return NumTraits<double>::epsilon(); }
  static belay::sym::Expr dummy_precision() { return NumTraits<double>::dummy_precision(); }
  static belay::sym::Expr highest() { return NumTraits<double>::highest(); }
  static belay::sym::Expr lowest() { return NumTraits<double>::lowest(); }
  static int digits10() { return NumTraits<double>::digits10(); }
};

// Mixed Expr/double arithmetic in Eigen expressions yields Expr.
template <typename BinaryOp>
struct ScalarBinaryOpTraits<belay::sym::Expr, double, BinaryOp> {
  using ReturnType = belay::sym::Expr;
};
template <typename BinaryOp>
struct ScalarBinaryOpTraits<double, belay::sym::Expr, BinaryOp> {
  using ReturnType = belay::sym::Expr;
};
}  // namespace Eigen
