// Expr: hash-consing, constant folding, trivial identities, bool conversion,
// comparisons, if_else, introspection and node lifetime.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "belay/sym/expr.hpp"
#include "belay/sym/function.hpp"

using belay::sym::Expr;
using belay::sym::Function;
using belay::sym::Op;

namespace {
// Evaluates a scalar expression of (x, y) at numbers through a compiled Function.
double eval2(const Expr& e, const Expr& x, const Expr& y, double xv, double yv) {
  Function f("eval2", {{"x", x}, {"y", y}}, {{"e", e}});
  return f({{xv}, {yv}}).at(0).at(0);
}
}  // namespace

TEST_CASE("symbols are distinct nodes even with the same name", "[expr]") {
  Expr a = Expr::symbol("a");
  Expr a2 = Expr::symbol("a");
  CHECK(a.is_symbol());
  CHECK(a.name() == "a");
  CHECK_FALSE(a.is_same(a2));
  CHECK(a.id() != a2.id());
  CHECK(a2.id() > a.id());
  CHECK(a.n_deps() == 0);
  Expr copy = a;
  CHECK(copy.is_same(a));
  CHECK(copy.id() == a.id());
}

TEST_CASE("symbols() names its entries", "[expr]") {
  auto v = belay::sym::symbols("q", 3);
  REQUIRE(v.size() == 3);
  CHECK(v(0).name() == "q[0]");
  CHECK(v(2).name() == "q[2]");
  auto m = belay::sym::symbols("M", 2, 3);
  REQUIRE(m.rows() == 2);
  REQUIRE(m.cols() == 3);
  CHECK(m(1, 2).name() == "M[1,2]");
  CHECK_FALSE(m(0, 1).is_same(m(1, 0)));
}

TEST_CASE("hash-consing shares identical operations", "[expr]") {
  Expr x = Expr::symbol("x"), y = Expr::symbol("y"), z = Expr::symbol("z");
  CHECK((x + y).is_same(x + y));
  CHECK((x * y).is_same(x * y));
  CHECK(sin(x).is_same(sin(x)));
  CHECK(atan2(x, y).is_same(atan2(x, y)));
  CHECK(if_else(x, y, z).is_same(if_else(x, y, z)));
  CHECK(belay::sym::make(Op::Add, x, y).is_same(x + y));
  CHECK(belay::sym::make(Op::Sin, x).is_same(sin(x)));
  CHECK((sin(x) * cos(y) + z).is_same(sin(x) * cos(y) + z));
  // Commutative operations are canonical in their operand order.
  CHECK((x + y).is_same(y + x));
  CHECK((x * y).is_same(y * x));
  CHECK(fmin(x, y).is_same(fmin(y, x)));
  CHECK(fmax(x, y).is_same(fmax(y, x)));
  CHECK((x == y).is_same(y == x));
  CHECK((x != y).is_same(y != x));
  CHECK(logic_and(x, y).is_same(logic_and(y, x)));
  CHECK(logic_or(x, y).is_same(logic_or(y, x)));
  // Non-commutative ones are not.
  CHECK_FALSE((x - y).is_same(y - x));
  CHECK_FALSE((x / y).is_same(y / x));
  CHECK_FALSE(pow(x, y).is_same(pow(y, x)));
  CHECK_FALSE(atan2(x, y).is_same(atan2(y, x)));
  CHECK_FALSE((x < y).is_same(y < x));
  // a > b is b < a.
  CHECK((x > y).is_same(y < x));
  CHECK((x >= y).is_same(y <= x));
  // Different operations on the same operands differ.
  CHECK_FALSE((x + y).is_same(x * y));
  CHECK_FALSE(sin(x).is_same(cos(x)));
}

TEST_CASE("operands and ops are introspectable", "[expr]") {
  Expr x = Expr::symbol("x"), y = Expr::symbol("y");
  Expr e = x - y;
  CHECK(e.op() == Op::Sub);
  REQUIRE(e.n_deps() == 2);
  CHECK(e.dep(0).is_same(x));
  CHECK(e.dep(1).is_same(y));
  CHECK(sin(x).n_deps() == 1);
  CHECK(if_else(x, y, x + y).n_deps() == 3);
  CHECK(belay::sym::arity(Op::Add) == 2);
  CHECK(belay::sym::arity(Op::Sin) == 1);
  CHECK(belay::sym::arity(Op::IfElse) == 3);
  CHECK(belay::sym::arity(Op::Const) == 0);
  CHECK(belay::sym::arity(Op::Symbol) == 0);
  CHECK(std::string(belay::sym::op_name(Op::Add)) == "add");
  CHECK(std::string(belay::sym::op_name(Op::Sin)) == "sin");
  CHECK_THROWS_AS(x.value(), std::logic_error);
  CHECK_THROWS_AS(e.name(), std::logic_error);
  CHECK_THROWS_AS(Expr(2.0).name(), std::logic_error);
  std::ostringstream os;
  os << sin(x);
  CHECK_THAT(os.str(), Catch::Contains("x"));
  CHECK_THAT(sin(x).str(), Catch::Contains("sin"));
  CHECK(os.str() == sin(x).str());
}

TEST_CASE("constants fold", "[expr]") {
  Expr a(2.0), b(3.0);
  CHECK(Expr().is_zero());
  CHECK(Expr(0).is_zero());
  CHECK(Expr(1).is_one());
  CHECK(Expr(2.5f).value() == 2.5);
  CHECK((a + b).is_constant());
  CHECK((a + b).value() == 5.0);
  CHECK((a - b).value() == -1.0);
  CHECK((a * b).value() == 6.0);
  CHECK((a / b).value() == 2.0 / 3.0);
  CHECK((-a).value() == -2.0);
  CHECK(sin(a).value() == std::sin(2.0));
  CHECK(cos(a).value() == std::cos(2.0));
  CHECK(tan(a).value() == std::tan(2.0));
  CHECK(exp(a).value() == std::exp(2.0));
  CHECK(log(a).value() == std::log(2.0));
  CHECK(sqrt(a).value() == std::sqrt(2.0));
  CHECK(asin(Expr(0.3)).value() == std::asin(0.3));
  CHECK(acos(Expr(0.3)).value() == std::acos(0.3));
  CHECK(atan(a).value() == std::atan(2.0));
  CHECK(atan2(a, b).value() == std::atan2(2.0, 3.0));
  CHECK(pow(a, b).value() == 8.0);
  CHECK(abs(Expr(-2.0)).value() == 2.0);
  CHECK(fabs(Expr(-2.0)).value() == 2.0);
  CHECK(fmin(a, b).value() == 2.0);
  CHECK(fmax(a, b).value() == 3.0);
  CHECK(tanh(a).value() == std::tanh(2.0));
  CHECK(sign(Expr(-2.0)).value() == -1.0);
  CHECK(sign(Expr(0.0)).value() == 0.0);
  CHECK(sign(a).value() == 1.0);
  CHECK(sq(b).value() == 9.0);
  // A folded tree is a single constant node.
  Expr t = sin(a) * cos(b) + exp(a) / b;
  CHECK(t.is_constant());
  CHECK(t.value() == Approx(std::sin(2.0) * std::cos(3.0) + std::exp(2.0) / 3.0).epsilon(1e-15));
  // Constants are hash-consed too.
  CHECK(Expr(7.0).is_same(Expr(7.0)));
  CHECK((a + b).is_same(Expr(5.0)));
  // Mixed literal arithmetic.
  Expr x = Expr::symbol("x");
  CHECK((x + 2).is_same(x + Expr(2.0)));
  CHECK((2 * x).is_same(x * 2.0));
}

TEST_CASE("trivial identities", "[expr]") {
  Expr x = Expr::symbol("x"), y = Expr::symbol("y");
  Expr e = sin(x) * y;
  for (const Expr& v : {x, e}) {
    CHECK((v * 0).is_zero());
    CHECK((0 * v).is_zero());
    CHECK((v * 1).is_same(v));
    CHECK((1 * v).is_same(v));
    CHECK((v + 0).is_same(v));
    CHECK((0 + v).is_same(v));
    CHECK((v - 0).is_same(v));
    CHECK((v - v).is_zero());
    CHECK((-(-v)).is_same(v));
    CHECK((v / 1).is_same(v));
    CHECK((v / v).is_one());
  }
  CHECK((e - sin(x) * y).is_zero());  // the same node, rebuilt
  // The further rewrites documented in docs/sym.md.
  CHECK((x * x).is_same(sq(x)));
  CHECK(pow(x, 2).is_same(sq(x)));
  CHECK((-(x - y)).is_same(y - x));
  CHECK(sqrt(sq(x)).is_same(abs(x)));
  CHECK(log(exp(x)).is_same(x));
  CHECK(if_else(y, e, e).is_same(e));
  Expr acc = x;
  acc += 0;
  CHECK(acc.is_same(x));
  acc *= 1;
  CHECK(acc.is_same(x));
  acc -= x;
  CHECK(acc.is_zero());
  acc = y;
  acc /= y;
  CHECK(acc.is_one());
  // x*0 kills a whole subtree: nothing of it survives.
  Expr big = (exp(x) + sin(y) * cos(x)) * Expr(0.0) + y;
  CHECK(big.is_same(y));
}

TEST_CASE("compound assignment builds the same nodes as the binary operators", "[expr]") {
  Expr x = Expr::symbol("x"), y = Expr::symbol("y");
  Expr a = x;
  a += y;
  CHECK(a.is_same(x + y));
  a = x;
  a -= y;
  CHECK(a.is_same(x - y));
  a = x;
  a *= y;
  CHECK(a.is_same(x * y));
  a = x;
  a /= y;
  CHECK(a.is_same(x / y));
}

TEST_CASE("bool conversion: constants convert, other expressions throw", "[expr]") {
  Expr x = Expr::symbol("x");
  CHECK(static_cast<bool>(Expr(1.0)));
  CHECK(static_cast<bool>(Expr(-0.5)));
  CHECK_FALSE(static_cast<bool>(Expr(0.0)));
  CHECK(static_cast<bool>(Expr(1.0) < Expr(2.0)));
  CHECK_FALSE(static_cast<bool>(Expr(3.0) < Expr(2.0)));
  CHECK_THROWS_AS(static_cast<bool>(x), std::logic_error);
  CHECK_THROWS_AS(static_cast<bool>(x > 0), std::logic_error);
  bool threw = false;
  try {
    if (x + 1 > 0) {
    }
  } catch (const std::logic_error& e) {
    threw = true;
    CHECK(std::string(e.what()).size() > 0);
  }
  CHECK(threw);
}

TEST_CASE("comparisons and logic produce 0/1 expressions", "[expr]") {
  Expr a(1.0), b(2.0);
  CHECK((a < b).value() == 1.0);
  CHECK((b < a).value() == 0.0);
  CHECK((a <= a).value() == 1.0);
  CHECK((a > b).value() == 0.0);
  CHECK((a >= b).value() == 0.0);
  CHECK((a == a).value() == 1.0);
  CHECK((a == b).value() == 0.0);
  CHECK((a != b).value() == 1.0);
  CHECK(logic_and(a, b).value() == 1.0);
  CHECK(logic_and(a, Expr(0.0)).value() == 0.0);
  CHECK(logic_or(Expr(0.0), b).value() == 1.0);
  CHECK(logic_or(Expr(0.0), Expr(0.0)).value() == 0.0);
  CHECK(logic_not(a).value() == 0.0);
  CHECK(logic_not(Expr(0.0)).value() == 1.0);

  Expr x = Expr::symbol("x"), y = Expr::symbol("y");
  CHECK((x < y).op() == Op::Lt);
  CHECK((x <= y).op() == Op::Le);
  CHECK((x == y).op() == Op::Eq);
  CHECK((x != y).op() == Op::Ne);
  CHECK(logic_and(x, y).op() == Op::And);
  CHECK(logic_or(x, y).op() == Op::Or);
  CHECK(logic_not(x).op() == Op::Not);
  // Evaluated: exactly 0 or 1.
  struct Case {
    double xv, yv;
  };
  for (Case c : {Case{1, 2}, Case{2, 1}, Case{1.5, 1.5}, Case{0, 3}, Case{-1, 0}}) {
    INFO("x=" << c.xv << " y=" << c.yv);
    CHECK(eval2(x < y, x, y, c.xv, c.yv) == (c.xv < c.yv ? 1.0 : 0.0));
    CHECK(eval2(x <= y, x, y, c.xv, c.yv) == (c.xv <= c.yv ? 1.0 : 0.0));
    CHECK(eval2(x > y, x, y, c.xv, c.yv) == (c.xv > c.yv ? 1.0 : 0.0));
    CHECK(eval2(x >= y, x, y, c.xv, c.yv) == (c.xv >= c.yv ? 1.0 : 0.0));
    CHECK(eval2(x == y, x, y, c.xv, c.yv) == (c.xv == c.yv ? 1.0 : 0.0));
    CHECK(eval2(x != y, x, y, c.xv, c.yv) == (c.xv != c.yv ? 1.0 : 0.0));
    CHECK(eval2(logic_and(x, y), x, y, c.xv, c.yv) == ((c.xv != 0 && c.yv != 0) ? 1.0 : 0.0));
    CHECK(eval2(logic_or(x, y), x, y, c.xv, c.yv) == ((c.xv != 0 || c.yv != 0) ? 1.0 : 0.0));
    CHECK(eval2(logic_not(x), x, y, c.xv, c.yv) == (c.xv == 0 ? 1.0 : 0.0));
    CHECK(eval2(sign(x - y), x, y, c.xv, c.yv) == belay::sym::sign(c.xv - c.yv));
  }
}

TEST_CASE("if_else selects without branching at trace time", "[expr]") {
  Expr x = Expr::symbol("x"), y = Expr::symbol("y");
  Expr e = if_else(x < y, sin(x), y * y);
  CHECK(e.op() == Op::IfElse);
  CHECK(eval2(e, x, y, 0.5, 2.0) == std::sin(0.5));
  CHECK(eval2(e, x, y, 3.0, 2.0) == 4.0);
  // Any nonzero condition selects the first branch.
  Expr g = if_else(x, y, -y);
  CHECK(eval2(g, x, y, -0.25, 2.0) == 2.0);
  CHECK(eval2(g, x, y, 0.0, 2.0) == -2.0);
  // A constant condition folds to the chosen branch.
  CHECK(if_else(Expr(1.0), x, y).is_same(x));
  CHECK(if_else(Expr(0.0), x, y).is_same(y));
  // The numeric twin agrees.
  CHECK(belay::sym::if_else(1.0, 2.0, 3.0) == 2.0);
  CHECK(belay::sym::if_else(0.0, 2.0, 3.0) == 3.0);
  CHECK(belay::sym::sq(-3.0) == 9.0);
}

TEST_CASE("pow with constant exponents and special values", "[expr]") {
  Expr x = Expr::symbol("x"), y = Expr::symbol("y");
  CHECK(eval2(pow(x, 2), x, y, -3.0, 0) == Approx(9.0).epsilon(1e-15));
  CHECK(eval2(pow(x, 3), x, y, -2.0, 0) == Approx(-8.0).epsilon(1e-15));
  CHECK(eval2(pow(x, 0.5), x, y, 4.0, 0) == Approx(2.0).epsilon(1e-15));
  CHECK(eval2(pow(x, y), x, y, 2.0, 10.0) == Approx(1024.0).epsilon(1e-15));
  CHECK(eval2(atan2(x, y), x, y, 1.0, -1.0) == Approx(std::atan2(1.0, -1.0)).epsilon(1e-15));
  CHECK(eval2(abs(x) + fmin(x, y) + fmax(x, y), x, y, -1.0, 2.0) ==
        Approx(1 - 1 + 2).epsilon(1e-15));
}

TEST_CASE("nodes are released when the last handle goes", "[expr]") {
  const std::size_t before = belay::sym::live_nodes();
  {
    Expr x = Expr::symbol("lifetime_x"), y = Expr::symbol("lifetime_y");
    Expr e = x;
    for (int i = 0; i < 100; ++i) e = sin(e) * y + Expr(static_cast<double>(i) + 0.123456);
    CHECK(belay::sym::live_nodes() > before + 100);
    Function f("lifetime", {{"x", x}, {"y", y}}, {{"e", e}});
    Function j = f.jacobian(0, 0);
    CHECK(j.n_out() == 1);
  }
  CHECK(belay::sym::live_nodes() == before);
}
