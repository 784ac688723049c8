// Bad input raises exceptions that say what is wrong and where; nothing crashes.
#include <catch2/catch.hpp>

#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "belay/sym/function.hpp"

using belay::sym::Expr;
using belay::sym::Function;
using belay::sym::MatrixX;
using belay::sym::Port;
using belay::sym::SparseExpr;
using belay::sym::Sparsity;
using belay::sym::VectorX;
using Catch::Contains;

namespace {
struct Fixture {
  VectorX x = belay::sym::symbols("xin", 3);
  Expr p = Expr::symbol("pin");
  Function f;
  Fixture() {
    VectorX y(2);
    y << x(0) * p, sin(x(1)) + x(2);
    f = Function("errfun", {{"xport", x}, {"pport", p}}, {{"yport", y}, {"sport", x(0) + x(1)}});
  }
};
}  // namespace

TEST_CASE("checked eval rejects buffers of the wrong size, naming Function and port", "[errors]") {
  Fixture fx;
  const Function& f = fx.f;
  Function::Workspace ws = f.workspace();
  std::vector<double> x(3, 0.5), p(1, 2.0), y(2), s(1);
  std::vector<double> x_short(2), y_long(3);

  auto eval = [&](std::vector<std::span<const double>> in, std::vector<std::span<double>> out) {
    f.eval(in, out, ws);
  };
  using S = std::span<const double>;
  using O = std::span<double>;
  REQUIRE_NOTHROW(eval({S(x), S(p)}, {O(y), O(s)}));
  CHECK(y[0] == 1.0);

  REQUIRE_THROWS_AS(eval({S(x_short), S(p)}, {O(y), O(s)}), std::invalid_argument);
  REQUIRE_THROWS_WITH(eval({S(x_short), S(p)}, {O(y), O(s)}),
                      Contains("errfun") && Contains("xport"));
  REQUIRE_THROWS_WITH(eval({S(x), S(x)}, {O(y), O(s)}), Contains("errfun") && Contains("pport"));
  REQUIRE_THROWS_AS(eval({S(x), S(p)}, {O(y_long), O(s)}), std::invalid_argument);
  REQUIRE_THROWS_WITH(eval({S(x), S(p)}, {O(y_long), O(s)}),
                      Contains("errfun") && Contains("yport"));
  REQUIRE_THROWS_WITH(eval({S(x), S(p)}, {O(y), O(y)}), Contains("errfun") && Contains("sport"));
  // Wrong number of ports.
  REQUIRE_THROWS_AS(eval({S(x)}, {O(y), O(s)}), std::invalid_argument);
  REQUIRE_THROWS_WITH(eval({S(x)}, {O(y), O(s)}), Contains("errfun"));
  REQUIRE_THROWS_AS(eval({S(x), S(p)}, {O(y)}), std::invalid_argument);
  REQUIRE_THROWS_AS(eval({S(x), S(p), S(p)}, {O(y), O(s)}), std::invalid_argument);
  // The convenience call checks too.
  REQUIRE_THROWS_WITH(f({{1.0, 2.0}, {3.0}}), Contains("errfun") && Contains("xport"));
  REQUIRE_THROWS_WITH(f({{1.0, 2.0, 3.0}, {3.0, 4.0}}), Contains("errfun") && Contains("pport"));
  REQUIRE_THROWS_AS(f({{1.0, 2.0, 3.0}}), std::invalid_argument);
  // And the Function still works afterwards.
  CHECK(f({x, p})[1][0] == 1.0);
}

TEST_CASE("a free symbol in an output that is not an input is rejected", "[errors]") {
  VectorX x = belay::sym::symbols("xa", 2);
  Expr stray = Expr::symbol("stray_symbol");
  VectorX y(2);
  y << x(0) + stray, x(1);
  REQUIRE_THROWS_AS(Function("freefun", {{"x", x}}, {{"yout", y}}), std::invalid_argument);
  REQUIRE_THROWS_WITH(Function("freefun", {{"x", x}}, {{"yout", y}}),
                      Contains("freefun") && Contains("stray_symbol") && Contains("yout"));
  // Deep inside a shared subexpression of a second output.
  Expr deep = sin(exp(x(0)) * cos(stray));
  REQUIRE_THROWS_WITH(Function("freefun2", {{"x", x}}, {{"aport", x(0)}, {"bport", deep}}),
                      Contains("freefun2") && Contains("stray_symbol") && Contains("bport"));
}

TEST_CASE("inputs that are not distinct pure symbols are rejected", "[errors]") {
  VectorX x = belay::sym::symbols("xb", 2);
  Expr y = Expr::symbol("yb");
  // An input entry that is an operation.
  VectorX bad(2);
  bad << x(0), x(1) + 1.0;
  REQUIRE_THROWS_AS(Function("notsym", {{"xin", bad}}, {{"o", x(0)}}), std::invalid_argument);
  REQUIRE_THROWS_WITH(Function("notsym", {{"xin", bad}}, {{"o", x(0)}}),
                      Contains("notsym") && Contains("xin"));
  // A constant as input.
  REQUIRE_THROWS_WITH(Function("constin", {{"cport", Expr(1.0)}}, {{"o", Expr(2.0)}}),
                      Contains("constin") && Contains("cport"));
  // A duplicated symbol across two inputs.
  REQUIRE_THROWS_AS(Function("dupfun", {{"a", x}, {"b", x(1)}}, {{"o", x(0)}}),
                    std::invalid_argument);
  REQUIRE_THROWS_WITH(Function("dupfun", {{"a", x}, {"b", x(1)}}, {{"o", x(0)}}),
                      Contains("dupfun") && Contains("xb[1]"));
  // Within one input.
  VectorX twice(2);
  twice << y, y;
  REQUIRE_THROWS_WITH(Function("dupfun2", {{"w", twice}}, {{"o", y}}),
                      Contains("dupfun2") && Contains("yb"));
  // A sparse (non-dense) input.
  SparseExpr sparse_in(Sparsity::from_triplets(2, 1, {1}, {0}), {y});
  REQUIRE_THROWS_WITH(Function("sparsein", {{"sport", sparse_in}}, {{"o", y}}),
                      Contains("sparsein") && Contains("sport"));
}

TEST_CASE("two ports with the same name are rejected", "[errors]") {
  Expr a = Expr::symbol("pa"), b = Expr::symbol("pb");
  REQUIRE_THROWS_AS(Function("dupports", {{"same", a}, {"same", b}}, {{"o", a + b}}),
                    std::invalid_argument);
  REQUIRE_THROWS_WITH(Function("dupports", {{"same", a}, {"same", b}}, {{"o", a + b}}),
                      Contains("dupports") && Contains("same"));
  REQUIRE_THROWS_WITH(Function("dupports2", {{"a", a}, {"b", b}}, {{"twice", a}, {"twice", b}}),
                      Contains("dupports2") && Contains("twice"));
}

TEST_CASE("free jacobian w.r.t. something that is not a distinct symbol throws", "[errors]") {
  VectorX x = belay::sym::symbols("xc", 2);
  const SparseExpr f(VectorX(x * 2.0));
  VectorX bad(2);
  bad << x(0), sin(x(1));
  REQUIRE_THROWS_AS(belay::sym::jacobian(f, bad), std::invalid_argument);
  REQUIRE_THROWS_WITH(belay::sym::jacobian(f, bad), Contains("jacobian") && Contains("xc[1]"));
  VectorX dup(2);
  dup << x(0), x(0);
  REQUIRE_THROWS_AS(belay::sym::jacobian(f, dup), std::invalid_argument);
  REQUIRE_THROWS_WITH(belay::sym::jacobian(f, dup), Contains("xc[0]"));
  REQUIRE_THROWS_AS(belay::sym::jacobian(f, SparseExpr(Expr(1.0))), std::invalid_argument);
  REQUIRE_THROWS_AS(belay::sym::gradient(x(0) * x(1), bad), std::invalid_argument);
  REQUIRE_THROWS_AS(belay::sym::substitute({x(0)}, {x(0) + 1.0}, {Expr(1.0)}),
                    std::invalid_argument);
  REQUIRE_THROWS_AS(belay::sym::substitute({x(0)}, {x(0), x(1)}, {Expr(1.0)}),
                    std::invalid_argument);
}

TEST_CASE("unknown port names and out-of-range indices", "[errors]") {
  Fixture fx;
  const Function& f = fx.f;
  REQUIRE_THROWS_AS(f.index_in("nope"), std::out_of_range);
  REQUIRE_THROWS_WITH(f.index_in("nope"),
                      Contains("nope") && Contains("errfun") && Contains("xport"));
  REQUIRE_THROWS_AS(f.index_out("nope"), std::out_of_range);
  REQUIRE_THROWS_WITH(f.index_out("zzz"),
                      Contains("zzz") && Contains("errfun") && Contains("yport"));
  REQUIRE_THROWS_WITH(f.jacobian("nope_out", "xport"), Contains("errfun") && Contains("nope_out"));
  REQUIRE_THROWS_WITH(f.jacobian("yport", "nope_in"), Contains("errfun") && Contains("nope_in"));
  // Integer indices out of range.
  REQUIRE_THROWS(f.jacobian(2, 0));
  REQUIRE_THROWS(f.jacobian(0, 2));
  REQUIRE_THROWS(f.jacobian(-1, 0));
  REQUIRE_THROWS(f.sparsity_in(5));
  REQUIRE_THROWS(f.name_out(-1));
  REQUIRE_THROWS(f.jac_sparsity(0, 7));
  REQUIRE_THROWS(f.gradient(1, 9));
  REQUIRE_THROWS(f.lagrangian_hessian({0, 5}, -1, 0));
  REQUIRE_THROWS(f.lagrangian_hessian({0}, 7, -1));
  REQUIRE_THROWS(f.lagrangian_hessian({0}, -1, 9));
  REQUIRE_THROWS(f.lagrangian_hessian({0, 0}, -1, 0));  // the same input twice
}

TEST_CASE("scalar-only derivatives of non-scalar outputs throw", "[errors]") {
  Fixture fx;
  const Function& f = fx.f;
  REQUIRE_THROWS_WITH(f.gradient(0, 0), Contains("errfun") && Contains("yport"));
  REQUIRE_THROWS_WITH(f.hessian(0, 0), Contains("errfun") && Contains("yport"));
  REQUIRE_THROWS_WITH(f.lagrangian_hessian({0}, 0, -1), Contains("errfun") && Contains("yport"));
  CHECK_NOTHROW(f.gradient(1, 0));
  CHECK_NOTHROW(f.hessian(1, 1));
}

TEST_CASE("symbolic call with badly shaped arguments throws", "[errors]") {
  Fixture fx;
  REQUIRE_THROWS_WITH(fx.f.call({SparseExpr(Expr(1.0)), SparseExpr(Expr(1.0))}),
                      Contains("errfun") && Contains("xport"));
  REQUIRE_THROWS_AS(fx.f.call({SparseExpr(VectorX(fx.x))}), std::invalid_argument);
}

TEST_CASE("errors about large shared expressions stay small and fast", "[errors]") {
  // 2 * 19 + 1 nodes; printed as a tree it would have about 2^20 leaves.
  Expr x = Expr::symbol("bigx");
  Expr e = x;
  for (int i = 0; i < 19; ++i) e = sin(e) + cos(e);
  std::string what;
  try {
    if (e > 0) what = "no throw";
  } catch (const std::logic_error& err) {
    what = err.what();
  }
  CHECK_FALSE(what.empty());
  CHECK(what != "no throw");
  CHECK(what.size() < 100000);
  // The same for an input that is not a symbol.
  std::string what2;
  try {
    Function("bignotsym", {{"bad", e}}, {{"o", x}});
  } catch (const std::invalid_argument& err) {
    what2 = err.what();
  }
  CHECK_THAT(what2, Contains("bignotsym") && Contains("bad"));
  CHECK(what2.size() < 100000);
}

TEST_CASE("make() with the wrong number of operands throws, even for constants", "[errors]") {
  using belay::sym::make;
  using belay::sym::Op;
  Expr a = Expr::symbol("ma");
  CHECK_THROWS_AS(make(Op::Sin, a, a), std::invalid_argument);
  CHECK_THROWS_AS(make(Op::Add, a), std::invalid_argument);
  CHECK_THROWS_AS(make(Op::Sin, a, a, a), std::invalid_argument);
  CHECK_THROWS_AS(make(Op::Add, Expr(2.0)), std::invalid_argument);
  CHECK_THROWS_AS(make(Op::Sin, Expr(2.0), Expr(1.0)), std::invalid_argument);
  CHECK_THROWS_AS(make(Op::Symbol, Expr(2.0)), std::invalid_argument);
  CHECK_THROWS_AS(make(Op::Const, a), std::invalid_argument);
}

TEST_CASE("malformed SparseExpr and Sparsity", "[errors]") {
  REQUIRE_THROWS_AS(SparseExpr(Sparsity::dense(2, 1), {Expr(1.0)}), std::invalid_argument);
  REQUIRE_THROWS_AS(Sparsity(2, 2, {0, 1, 3}, {0, 1}), std::invalid_argument);
  // Reading a symbol's value or a constant's name: a logic_error, not a crash.
  REQUIRE_THROWS_AS(Expr::symbol("v").value(), std::logic_error);
  REQUIRE_THROWS_WITH(static_cast<bool>(Expr::symbol("branchy") < 1.0), Contains("branchy"));
  // An operand index out of range.
  REQUIRE_THROWS(sin(Expr::symbol("w")).dep(3));
}
