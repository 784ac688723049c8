// Random expression trees over every operation, written once as a template
// on the scalar: generating with the same seed for T = double and T = Expr
// makes the same random choices, so the double result is the reference value
// of the traced expression. Domains are kept safe (positive arguments of
// sqrt/log/pow, |argument| < 1 for asin/acos, bounded arguments of tan/exp).
#pragma once

#include <cmath>
#include <random>
#include <type_traits>
#include <vector>

#include "belay/sym/expr.hpp"

namespace symtest {

// The kinds of node the generator can put at a given place.
enum class Kind : int {
  Add,
  Sub,
  Mul,
  Div,
  Neg,
  Sqrt,
  Sin,
  Cos,
  Tan,
  Asin,
  Acos,
  Atan,
  Atan2,
  Exp,
  Log,
  Pow,
  PowConst,
  Abs,
  Fmin,
  Fmax,
  Tanh,
  Sign,
  Sq,
  Compare,
  Logic,
  IfElse,
  Count
};
inline constexpr int kNumKinds = static_cast<int>(Kind::Count);

inline const char* kind_name(Kind k) {
  static const char* names[] = {"add",  "sub", "mul",  "div",   "neg",    "sqrt",  "sin",
                                "cos",  "tan", "asin", "acos",  "atan",   "atan2", "exp",
                                "log",  "pow", "powc", "abs",   "fmin",   "fmax",  "tanh",
                                "sign", "sq",  "cmp",  "logic", "if_else"};
  static_assert(sizeof(names) / sizeof(names[0]) == kNumKinds);
  const int i = static_cast<int>(k);
  return i >= 0 && i < kNumKinds ? names[i] : "random";
}

// Numeric twins of sym::logic_and / logic_or / logic_not (0/1 results).
inline double logic_and(double a, double b) {
  return (a != 0 && b != 0) ? 1.0 : 0.0;
}
inline double logic_or(double a, double b) {
  return (a != 0 || b != 0) ? 1.0 : 0.0;
}
inline double logic_not(double a) {
  return a == 0 ? 1.0 : 0.0;
}

template <typename T>
T to_scalar(const T& v) {
  return v;
}
inline double to_scalar(bool v) {
  return v ? 1.0 : 0.0;
}

template <typename T>
class RandomTree {
 public:
  RandomTree(std::mt19937& rng, const std::vector<T>& x) : rng_(rng), x_(x) {}

  // A tree of at most `depth` levels below a root of kind `root` (or random if Count).
  T make(int depth, Kind root = Kind::Count) {
    if (root == Kind::Count) return node(depth);
    return apply(root, depth);
  }

 private:
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }

  T leaf() {
    if (pick(5) == 0) return T(uniform(-2.0, 2.0));
    return x_[static_cast<std::size_t>(pick(static_cast<int>(x_.size())))];
  }

  T node(int depth) {
    if (depth <= 0 || pick(6) == 0) return leaf();
    return apply(static_cast<Kind>(pick(kNumKinds)), depth);
  }

  T apply(Kind k, int depth) {
    using belay::sym::if_else;
    using belay::sym::sign;
    using belay::sym::sq;
    using std::abs;
    using std::acos;
    using std::asin;
    using std::atan;
    using std::atan2;
    using std::cos;
    using std::exp;
    using std::fmax;
    using std::fmin;
    using std::log;
    using std::pow;
    using std::sin;
    using std::sqrt;
    using std::tan;
    using std::tanh;
    const int d = depth - 1;
    // Children are generated in a fixed order (named variables, never inside
    // one expression with unspecified evaluation order).
    switch (k) {
      case Kind::Add: {
        T a = node(d);
        T b = node(d);
        return a + b;
      }
      case Kind::Sub: {
        T a = node(d);
        T b = node(d);
        return a - b;
      }
      case Kind::Mul: {
        T a = node(d);
        T b = node(d);
        return a * b;
      }
      case Kind::Div: {
        T a = node(d);
        T b = node(d);
        return a / (sq(b) + 0.5);
      }
      case Kind::Neg: {
        T a = node(d);
        return -a;
      }
      case Kind::Sqrt: {
        T a = node(d);
        return sqrt(sq(a) + 0.5);
      }
      case Kind::Sin: {
        T a = node(d);
        return sin(a);
      }
      case Kind::Cos: {
        T a = node(d);
        return cos(a);
      }
      case Kind::Tan: {
        T a = node(d);
        return tan(tanh(a));
      }
      case Kind::Asin: {
        T a = node(d);
        return asin(0.9 * tanh(a));
      }
      case Kind::Acos: {
        T a = node(d);
        return acos(0.9 * tanh(a));
      }
      case Kind::Atan: {
        T a = node(d);
        return atan(a);
      }
      case Kind::Atan2: {
        T a = node(d);
        T b = node(d);
        return atan2(a, b + 0.1);
      }
      case Kind::Exp: {
        T a = node(d);
        return exp(tanh(a));
      }
      case Kind::Log: {
        T a = node(d);
        return log(sq(a) + 0.5);
      }
      case Kind::Pow: {
        T a = node(d);
        T b = node(d);
        return pow(sq(a) + 0.5, 1.5 * tanh(b));
      }
      case Kind::PowConst: {
        T a = node(d);
        const int e = 2 + pick(2);
        if (pick(2) == 0) return pow(a, T(e));  // integer power of any base
        return pow(sq(a) + 0.5, T(0.5 + e));    // fractional power of a positive base
      }
      case Kind::Abs: {
        T a = node(d);
        return abs(a);
      }
      case Kind::Fmin: {
        T a = node(d);
        T b = node(d);
        return fmin(a, b);
      }
      case Kind::Fmax: {
        T a = node(d);
        T b = node(d);
        return fmax(a, b);
      }
      case Kind::Tanh: {
        T a = node(d);
        return tanh(a);
      }
      case Kind::Sign: {
        T a = node(d);
        T b = node(d);
        return sign(a) * b;
      }
      case Kind::Sq: {
        T a = node(d);
        return sq(a);
      }
      case Kind::Compare: {
        T a = node(d);
        T b = node(d);
        T c = node(d);
        T s;
        switch (pick(6)) {
          case 0:
            s = to_scalar(a < b);
            break;
          case 1:
            s = to_scalar(a <= b);
            break;
          case 2:
            s = to_scalar(a > b);
            break;
          case 3:
            s = to_scalar(a >= b);
            break;
          case 4:
            s = to_scalar(a == b);
            break;
          default:
            s = to_scalar(a != b);
            break;
        }
        return s * c + c;
      }
      case Kind::Logic: {
        T a = node(d);
        T b = node(d);
        T c = node(d);
        T p = to_scalar(a < b);
        T q = to_scalar(b < c);
        T s;
        switch (pick(3)) {
          case 0:
            s = logic_and(p, q);
            break;
          case 1:
            s = logic_or(p, q);
            break;
          default:
            s = logic_not(p);
            break;
        }
        return s * a - c;
      }
      case Kind::IfElse: {
        T a = node(d);
        T b = node(d);
        T c = node(d);
        T e = node(d);
        if (pick(4) == 0) return if_else(a, c, e);  // any nonzero value selects c
        return if_else(to_scalar(a < b), c, e);
      }
      case Kind::Count:
        break;
    }
    return leaf();
  }

  std::mt19937& rng_;
  const std::vector<T>& x_;
};

}  // namespace symtest
