// Function API: ports, sparsity, evaluation paths, null buffers, dump, symbolic call.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "belay/sym/function.hpp"
#include "fd.hpp"

using belay::sym::Expr;
using belay::sym::Function;
using belay::sym::MatrixX;
using belay::sym::SparseExpr;
using belay::sym::Sparsity;
using belay::sym::VectorX;
using namespace symtest;

namespace {
// f(x (3), A (2x2), t) -> y = [x0*t, sin(x1) + A(1,0), x2^2] (3), B = A*t (2x2), s = x0 + A(0,1)*t
// (scalar).
struct Sample {
  VectorX x = belay::sym::symbols("x", 3);
  MatrixX A = belay::sym::symbols("A", 2, 2);
  Expr t = Expr::symbol("t");
  Function f;
  Sample() {
    VectorX y(3);
    y << x(0) * t, sin(x(1)) + A(1, 0), sq(x(2));
    MatrixX B = A * t;
    f = Function("sample", {{"x", x}, {"A", A}, {"t", t}},
                 {{"y", y}, {"B", B}, {"s", x(0) + A(0, 1) * t}});
  }
  static std::vector<double> reference_y(const Vec& x, const Vec& A, double t) {
    return {x[0] * t, std::sin(x[1]) + A[1], x[2] * x[2]};
  }
};
}  // namespace

TEST_CASE("an empty Function has no ports", "[function]") {
  Function e;
  CHECK(e.n_in() == 0);
  CHECK(e.n_out() == 0);
  CHECK(e(std::vector<std::vector<double>>{}).empty());
}

TEST_CASE("names, indices and port sparsity", "[function]") {
  Sample s;
  const Function& f = s.f;
  CHECK(f.name() == "sample");
  REQUIRE(f.n_in() == 3);
  REQUIRE(f.n_out() == 3);
  CHECK(f.name_in(0) == "x");
  CHECK(f.name_in(1) == "A");
  CHECK(f.name_in(2) == "t");
  CHECK(f.name_out(0) == "y");
  CHECK(f.name_out(2) == "s");
  CHECK(f.index_in("A") == 1);
  CHECK(f.index_in("t") == 2);
  CHECK(f.index_out("B") == 1);
  CHECK(f.sparsity_in(0) == Sparsity::dense(3, 1));
  CHECK(f.sparsity_in(1) == Sparsity::dense(2, 2));
  CHECK(f.sparsity_in(2) == Sparsity::dense(1, 1));
  CHECK(f.sparsity_out(1) == Sparsity::dense(2, 2));
  CHECK(f.nnz_in(1) == 4);
  CHECK(f.nnz_out(0) == 3);
  CHECK(f.expr_in(0).nonzeros.size() == 3);
  CHECK(f.expr_in(0).nonzeros[1].is_same(s.x(1)));
  CHECK(f.expr_in(1).nonzeros[1].is_same(s.A(1, 0)));  // column-major
  CHECK(f.expr_out(2).nonzeros[0].is_same(s.x(0) + s.A(0, 1) * s.t));
  // Dependency structure straight from the graph.
  CHECK(f.jac_sparsity(0, 0) == Sparsity::from_triplets(3, 3, {0, 1, 2}, {0, 1, 2}));
  CHECK(f.jac_sparsity(0, 1) == Sparsity::from_triplets(3, 4, {1}, {1}));
  CHECK(f.jac_sparsity(0, 2) == Sparsity::from_triplets(3, 1, {0}, {0}));
  CHECK(f.jac_sparsity(1, 0) == Sparsity::empty(4, 3));
  CHECK(f.jac_sparsity(2, 1) == Sparsity::from_triplets(1, 4, {0}, {2}));
}

TEST_CASE("all evaluation paths agree", "[function]") {
  Sample s;
  const Function& f = s.f;
  const Vec x{0.3, -1.2, 2.0}, A{1.0, 2.0, 3.0, 4.0};
  const double t = 0.5;
  const auto r = f({x, A, {t}});
  REQUIRE(r.size() == 3);
  const Vec yref = Sample::reference_y(x, A, t);
  for (int i = 0; i < 3; ++i)
    CHECK(close(r[0][static_cast<std::size_t>(i)], yref[static_cast<std::size_t>(i)], 1e-15));
  CHECK(r[1] == Vec{0.5, 1.0, 1.5, 2.0});
  CHECK(close(r[2][0], 0.3 + 3.0 * 0.5, 1e-15));

  // Unchecked.
  std::vector<double> work(f.n_work());
  Vec y(3), B(4), sc(1);
  const double* in[3] = {x.data(), A.data(), &t};
  double* out[3] = {y.data(), B.data(), sc.data()};
  f.eval(in, out, work.data());
  CHECK(y == r[0]);
  CHECK(B == r[1]);
  CHECK(sc == r[2]);

  // Checked, reusing one workspace many times.
  Function::Workspace ws = f.workspace();
  CHECK(ws.work.size() >= f.n_work());
  const std::span<const double> sin_[3] = {x, A, std::span<const double>(&t, 1)};
  Vec y2(3), B2(4), s2(1);
  const std::span<double> sout[3] = {y2, B2, s2};
  for (int k = 0; k < 3; ++k) f.eval(sin_, sout, ws);
  CHECK(y2 == r[0]);
  CHECK(B2 == r[1]);
  CHECK(s2 == r[2]);
  // A default Workspace is sized by the checked call.
  Function::Workspace empty_ws;
  Vec y3(3), B3(4), s3(1);
  const std::span<double> sout3[3] = {y3, B3, s3};
  f.eval(sin_, sout3, empty_ws);
  CHECK(y3 == r[0]);
}

TEST_CASE("a null input reads zeros and a null output is skipped", "[function]") {
  Sample s;
  const Function& f = s.f;
  const Vec x{0.3, -1.2, 2.0}, A{1.0, 2.0, 3.0, 4.0}, zeros4(4, 0.0);
  const double t = 0.5;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<double> work(f.n_work());
  // Unchecked: nullptr for A reads zeros.
  {
    Vec y(3, nan), B(4, nan), sc(1, nan);
    const double* in[3] = {x.data(), nullptr, &t};
    double* out[3] = {y.data(), B.data(), sc.data()};
    f.eval(in, out, work.data());
    const auto ref = f({x, zeros4, {t}});
    CHECK(y == ref[0]);
    CHECK(B == ref[1]);
    CHECK(sc == ref[2]);
  }
  // Unchecked: nullptr outputs are skipped (others still written).
  {
    Vec y(3, nan), sc(1, nan);
    const double* in[3] = {x.data(), A.data(), &t};
    double* out[3] = {y.data(), nullptr, sc.data()};
    f.eval(in, out, work.data());
    const auto ref = f({x, A, {t}});
    CHECK(y == ref[0]);
    CHECK(sc == ref[2]);
    double* none[3] = {nullptr, nullptr, nullptr};
    f.eval(in, none, work.data());  // nothing to write: must not crash
  }
  // Checked: empty spans mean zeros / skip.
  {
    Function::Workspace ws;
    Vec y(3, nan), sc(1, nan);
    const std::span<const double> in[3] = {x, std::span<const double>(),
                                           std::span<const double>(&t, 1)};
    const std::span<double> out[3] = {y, std::span<double>(), sc};
    f.eval(in, out, ws);
    const auto ref = f({x, zeros4, {t}});
    CHECK(y == ref[0]);
    CHECK(sc == ref[2]);
  }
  // The convenience call: an empty vector is zeros.
  const auto r = f({x, {}, {t}});
  CHECK(r[1] == Vec(4, 0.0));
  CHECK(r[0] == f({x, zeros4, {t}})[0]);
}

TEST_CASE("sparse outputs, constants and pass-through outputs", "[function]") {
  VectorX x = belay::sym::symbols("x", 2);
  // 3x3 output with nonzeros at (2,0), (0,1), (1,2) in CCS order.
  const Sparsity sp = Sparsity::from_triplets(3, 3, {2, 0, 1}, {0, 1, 2});
  SparseExpr so(sp, {x(0) * x(1), cos(x(0)), Expr(7.0)});
  VectorX dense_with_zero(3);
  dense_with_zero << x(1), Expr(0.0), x(0);
  Function f("shapes", {{"x", x}},
             {{"S", so}, {"D", dense_with_zero}, {"c", Expr(-2.5)}, {"id", x}});
  CHECK(f.sparsity_out(0) == sp);
  CHECK(f.nnz_out(0) == 3);
  CHECK(f.nnz_out(1) == 3);  // dense ports stay dense, zeros included
  const auto r = f({{2.0, 3.0}});
  CHECK(r[0] == Vec{6.0, std::cos(2.0), 7.0});
  CHECK(r[1] == Vec{3.0, 0.0, 2.0});
  CHECK(r[2] == Vec{-2.5});
  CHECK(r[3] == Vec{2.0, 3.0});
  // Jacobian of a sparse output: numel(out) = 9 rows, column-major numbering.
  const Function j = f.jacobian(0, 0);
  const Sparsity& jsp = j.sparsity_out(0);
  CHECK(jsp.rows() == 9);
  CHECK(jsp.cols() == 2);
  // (2,0) is entry 2, (0,1) is entry 3, (1,2) is entry 7 (a constant: no row).
  CHECK(jsp == Sparsity::from_triplets(9, 2, {2, 2, 3}, {0, 1, 0}));
  const Eigen::MatrixXd jd = eval_dense(j, 0, {{2.0, 3.0}});
  CHECK(jd(2, 0) == 3.0);
  CHECK(jd(2, 1) == 2.0);
  CHECK(close(jd(3, 0), -std::sin(2.0), 1e-15));
  // Jacobian of a pass-through output is the identity.
  CHECK(f.jacobian(3, 0).sparsity_out(0) == Sparsity::from_triplets(2, 2, {0, 1}, {0, 1}));
  CHECK(f({{2.0, 3.0}}).size() == 4);
  CHECK(f.jacobian(3, 0)({{2.0, 3.0}})[0] == Vec{1.0, 1.0});
  // Jacobian of a constant output: empty.
  CHECK(f.jacobian(2, 0).sparsity_out(0).nnz() == 0);
}

TEST_CASE("derivative Functions keep the inputs of their source", "[function]") {
  Sample s;
  const Function j = s.f.jacobian("y", "x");
  REQUIRE(j.n_in() == 3);
  for (int i = 0; i < 3; ++i) {
    CHECK(j.name_in(i) == s.f.name_in(i));
    CHECK(j.sparsity_in(i) == s.f.sparsity_in(i));
  }
  CHECK(j.n_out() >= 1);
  CHECK(j.sparsity_out(0) == s.f.jac_sparsity(0, 0));
  const Function g = s.f.gradient(2, 1);
  CHECK(g.sparsity_out(0) == Sparsity::dense(4, 1));
  CHECK(g({{0, 0, 0}, {1, 2, 3, 4}, {0.5}})[0] == Vec{0.0, 0.0, 0.5, 0.0});
  const Function h = s.f.hessian(2, 1);  // s is linear in A: an empty Hessian
  CHECK(h.sparsity_out(0).rows() == 4);
  CHECK(h.sparsity_out(0).nnz() == 0);
  // Mixed second derivative d2 s / dA dt appears in the Lagrangian Hessian w.r.t. (A, t).
  const Function lh = s.f.lagrangian_hessian({1, 2}, 2, -1);
  CHECK(lh.sparsity_out(0) == Sparsity::from_triplets(5, 5, {4}, {2}));
  CHECK(lh({{0, 0, 0}, {1, 2, 3, 4}, {0.5}, {3.0}})[0] == Vec{3.0});
}

TEST_CASE("sparse constraint outputs: lambda has one entry per nonzero of g (function.hpp)",
          "[function]") {
  VectorX x = belay::sym::symbols("x", 2);
  // g is 3x1 with nonzeros at rows 0 and 2.
  SparseExpr g(Sparsity::from_triplets(3, 1, {0, 2}, {0, 0}), {sq(x(0)), x(0) * x(1)});
  Function f("sparse_con", {{"x", x}}, {{"g", g}});
  const Function h = f.lagrangian_hessian({0}, -1, 0);
  REQUIRE(h.n_in() == 2);
  CHECK(h.name_in(1) == "lambda");
  // function.hpp: inputs ... "lambda" (one multiplier per nonzero of g, nnz_out(g)).
  CHECK(h.nnz_in(1) == 2);
  // lambda = (1, 1): H = d2(x0^2 + x0 x1) = [[2, 1], [1, 0]], lower triangle (0,0), (1,0).
  auto r = h({{0.3, -0.4}, {1.0, 1.0}});
  REQUIRE(h.nnz_out(0) == 2);
  CHECK(r[0][0] == 2.0);
  CHECK(r[0][1] == 1.0);
}

TEST_CASE("many ports: the checked path beyond the on-stack buffers", "[function]") {
  std::vector<belay::sym::Port> ins, outs;
  Expr s = 0;
  for (int i = 0; i < 40; ++i) {
    Expr v = Expr::symbol("v" + std::to_string(i));
    ins.push_back({"in" + std::to_string(i), v});
    s = s + v * static_cast<double>(i);
    outs.push_back({"out" + std::to_string(i), s});
  }
  const Function f("many_ports", ins, outs);
  REQUIRE(f.n_in() == 40);
  std::vector<std::vector<double>> in(40, Vec{1.0});
  in[3] = {};  // zeros
  const auto r = f(in);
  REQUIRE(r.size() == 40);
  CHECK(r[2][0] == 0.0 + 1.0 + 2.0);
  CHECK(r[39][0] == 39.0 * 40.0 / 2.0 - 3.0);
  CHECK(f.index_in("in37") == 37);
  CHECK(f.jacobian("out39", "in5")(in)[0] == Vec{5.0});
}

TEST_CASE("empty ports", "[function]") {
  VectorX z = belay::sym::symbols("z", 0);
  Expr a = Expr::symbol("a");
  const Function f("empty_ports", {{"z", z}, {"a", a}},
                   {{"o", sin(a)}, {"e", SparseExpr(MatrixX(0, 0))}});
  CHECK(f.nnz_in(0) == 0);
  CHECK(f.nnz_out(1) == 0);
  const auto r = f({{}, {0.5}});
  CHECK(r[0][0] == std::sin(0.5));
  CHECK(r[1].empty());
  CHECK(f.jacobian(0, 0).sparsity_out(0).nnz() == 0);
  CHECK(f.jacobian(1, 1).sparsity_out(0).rows() == 0);
  const Function h = f.lagrangian_hessian({0, 1}, 0, -1);
  CHECK(h.sparsity_out(0) == Sparsity::lower(1));
  CHECK(close(h({{}, {0.5}, {2.0}})[0][0], -2.0 * std::sin(0.5), 1e-15));
}

TEST_CASE("introspection: instruction counts and dump", "[function]") {
  Expr x = Expr::symbol("x"), y = Expr::symbol("y");
  Function f("dumpme", {{"xin", x}, {"yin", y}},
             {{"prod", sin(x) * y}, {"shared", sin(x) * sin(x) + sin(x)}});
  // sin, mul, then (sin*sin or sq), add: sin(x) computed once.
  CHECK(f.n_nodes() == 4);
  CHECK(f.n_instructions() >= f.n_nodes());
  const std::string d = f.dump();
  CHECK_THAT(d, Catch::Contains("dumpme"));
  CHECK_THAT(d, Catch::Contains("xin"));
  CHECK_THAT(d, Catch::Contains("yin"));
  CHECK_THAT(d, Catch::Contains("prod"));
  CHECK_THAT(d, Catch::Contains("shared"));
  CHECK_THAT(d, Catch::Contains(std::to_string(f.n_instructions())));
  CHECK_THAT(d, Catch::Contains("sin"));
  const std::string brief = f.dump(false);
  CHECK_THAT(brief, Catch::Contains("xin"));
  CHECK_THAT(brief, Catch::Contains(std::to_string(f.n_instructions())));
  CHECK(brief.size() < d.size());
  // A Function whose outputs are just its inputs needs no operations.
  Function id("id", {{"x", x}}, {{"y", x}});
  CHECK(id.n_nodes() == 0);
}

TEST_CASE("symbolic call substitutes and equals evaluation", "[function]") {
  Sample s;
  const Function& f = s.f;
  // New symbols u (2), and arguments built from them.
  VectorX u = belay::sym::symbols("u", 2);
  VectorX xa(3);
  xa << u(0) * u(1), exp(u(0)), Expr(1.5);
  MatrixX Aa(2, 2);
  Aa << u(0), Expr(2.0), sin(u(1)), u(1);
  const std::vector<SparseExpr> res = f.call({xa, Aa, u(0) - u(1)});
  REQUIRE(res.size() == 3);
  CHECK(res[0].sparsity == f.sparsity_out(0));
  CHECK(res[1].sparsity == f.sparsity_out(1));
  const Function g("called", {{"u", u}}, {{"y", res[0]}, {"B", res[1]}, {"s", res[2]}});
  std::mt19937 rng(5);
  for (int k = 0; k < 5; ++k) {
    const Vec uv = random_vec(rng, 2);
    const Vec xv{uv[0] * uv[1], std::exp(uv[0]), 1.5};
    const Vec Av{uv[0], std::sin(uv[1]), 2.0, uv[1]};  // column-major
    const auto a = g({uv});
    const auto b = f({xv, Av, {uv[0] - uv[1]}});
    for (int o = 0; o < 3; ++o)
      for (std::size_t i = 0; i < a[static_cast<std::size_t>(o)].size(); ++i)
        CHECK(close(a[static_cast<std::size_t>(o)][i], b[static_cast<std::size_t>(o)][i], 1e-14));
  }
  // Calling with its own inputs gives back its outputs, node for node.
  const auto same = f.call({f.expr_in(0), f.expr_in(1), f.expr_in(2)});
  for (int o = 0; o < 3; ++o)
    for (std::size_t i = 0; i < same[static_cast<std::size_t>(o)].nonzeros.size(); ++i)
      CHECK(same[static_cast<std::size_t>(o)].nonzeros[i].is_same(f.expr_out(o).nonzeros[i]));
  // Calling a derivative symbolically, then differentiating again, works.
  const Function j = f.jacobian(0, 0);
  const auto jc = j.call({xa, Aa, u(0) - u(1)});
  CHECK(jc[0].sparsity == j.sparsity_out(0));
}

TEST_CASE("SparseExpr basics", "[function]") {
  Expr a = Expr::symbol("a");
  const SparseExpr s(a);
  CHECK(s.rows() == 1);
  CHECK(s.cols() == 1);
  CHECK(s.nnz() == 1);
  MatrixX m(2, 2);
  m << a, Expr(0.0), Expr(1.0), a * a;  // row by row
  const SparseExpr d(m);
  CHECK(d.sparsity == Sparsity::dense(2, 2));
  CHECK(d.nonzeros[1].is_one());  // column-major
  CHECK(d.nonzeros[2].is_zero());
  const SparseExpr sp(Sparsity::from_triplets(2, 2, {1}, {0}), {a});
  const MatrixX back = sp.dense();
  CHECK(back(1, 0).is_same(a));
  CHECK(back(0, 0).is_zero());
  CHECK(back(1, 1).is_zero());
  const SparseExpr fixed(Eigen::Matrix<Expr, 2, 1>(a, a + 1.0));
  CHECK(fixed.sparsity == Sparsity::dense(2, 1));
}
