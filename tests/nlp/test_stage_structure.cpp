// Tests of the stage structure of nlp::StagedProblem (stage_structure.hpp): instances placed in
// their stages, dense blocks equal to the flat NLP at random points, explicit dynamics checked
// on the pattern, and problems that do not fit refused with a reason.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "belay/nlp/stage_structure.hpp"
#include "belay/nlp/staged.hpp"

using namespace belay;
using nlp::Range;
using nlp::StagedProblem;
using sym::Expr;
using sym::VectorX;

namespace {

std::vector<double> random_vector(int n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> d(-1, 1);
  std::vector<double> v(static_cast<std::size_t>(n));
  for (double& x : v) x = d(gen);
  return v;
}

VectorX cat(std::initializer_list<VectorX> parts) {
  Eigen::Index n = 0;
  for (const auto& p : parts) n += p.size();
  VectorX out(n);
  Eigen::Index i = 0;
  for (const auto& p : parts) {
    out.segment(i, p.size()) = p;
    i += p.size();
  }
  return out;
}

std::vector<int> range(int first, int n) {
  std::vector<int> v;
  for (int i = 0; i < n; ++i) v.push_back(first + i);
  return v;
}

std::vector<int> join(std::initializer_list<std::vector<int>> parts) {
  std::vector<int> v;
  for (const auto& p : parts) v.insert(v.end(), p.begin(), p.end());
  return v;
}

// Three stages, nx = 2, nu = 1, one parameter: [x0 u0 x1 u1 x2 p], 9 variables.
//   dynamics  (explicit unless `implicit`)  F(x, u, p) - x_next
//   path row  x0 u + x1^2 <= 1 at stages 0, 1; cost x0^2 u + p^2 + x1 p at stages 0, 1
//   final     x0 x1 = 0.5 on x2; cost (x0 - p)^2 on x2
struct Chain {
  static constexpr int nx = 2, nu = 1, K = 3;
  static int x(int k) { return 3 * k; }
  static int u(int k) { return 3 * k + 2; }
  static constexpr int p = 8, n = 9;

  explicit Chain(bool implicit = false, bool explicit_claim = true) : nlp(n) {
    const VectorX X = sym::symbols("x", nx), U = sym::symbols("u", nu), XN = sym::symbols("xn", nx),
                  P = sym::symbols("p", 1);
    VectorX F(2);
    F[0] = X[0] + P[0] * X[1] * U[0];
    F[1] = sym::sin(X[1]) * U[0] + X[0] * X[0];
    VectorX g = F - XN;
    if (implicit) g[1] = g[1] + XN[0] * XN[1];  // reads x_next nonlinearly
    const int dyn = nlp.add_block("dynamics", cat({X, U, XN, P}), VectorX(0), nullptr, g);
    VectorX row(1);
    row[0] = X[0] * U[0] + X[1] * X[1];
    const Expr c = X[0] * X[0] * U[0] + P[0] * P[0] + X[1] * P[0];
    const int path = nlp.add_block("path", cat({X, U, P}), VectorX(0), &c, row);
    VectorX fin(1);
    fin[0] = X[0] * X[1];
    const Expr cf = (X[0] - P[0]) * (X[0] - P[0]);
    const int final = nlp.add_block("final", cat({X, P}), VectorX(0), &cf, fin);
    for (int k = 0; k + 1 < K; ++k)
      nlp.add_instance(dyn, join({range(x(k), 3), range(x(k + 1), 2), {p}}), {}, {0, 0}, {0, 0});
    for (int k = 0; k + 1 < K; ++k)
      nlp.add_instance(path, join({range(x(k), 3), {p}}), {}, {-1e20}, {1});
    nlp.add_instance(final, join({range(x(2), 2), {p}}), {}, {0.5}, {0.5});
    declare(explicit_claim);
  }
  void declare(bool explicit_claim) {
    nlp.declare_stages({{{x(0), 2}, {u(0), 1}}, {{x(1), 2}, {u(1), 1}}, {{x(2), 2}, {}}}, {p, 1},
                       explicit_claim);
  }
  StagedProblem nlp;
};

}  // namespace

TEST_CASE("stage structure: stages, rows and column offsets", "[nlp][stages]") {
  Chain c;
  c.nlp.finalize();
  nlp::StageStructure* ss = c.nlp.stage_structure();
  REQUIRE(ss != nullptr);
  CHECK(c.nlp.stage_structure_error().empty());
  CHECK(ss->n_stages() == 3);
  CHECK(ss->explicit_dynamics());
  CHECK(ss->parameters().offset == Chain::p);
  const nlp::StageInfo& s0 = ss->stage(0);
  CHECK(s0.nv() == 2 + 1 + 2 + 1);
  CHECK(s0.col_u() == 2);
  CHECK(s0.col_next() == 3);
  CHECK(s0.col_p() == 5);
  CHECK(s0.dynamics_rows == std::vector<int>{0, 1});
  CHECK(s0.rows == std::vector<int>{4});  // dynamics rows 0-3, then path rows 4, 5, final 6
  CHECK(ss->stage(1).dynamics_rows == std::vector<int>{2, 3});
  CHECK(ss->stage(1).rows == std::vector<int>{5});
  const nlp::StageInfo& s2 = ss->stage(2);
  CHECK(s2.u.size == 0);
  CHECK(s2.nx_next == 0);
  CHECK(s2.nv() == 3);
  CHECK(s2.dynamics_rows.empty());
  CHECK(s2.rows == std::vector<int>{6});
}

TEST_CASE("stage structure: blocks equal the flat NLP at random points", "[nlp][stages]") {
  for (bool implicit : {false, true}) {
    INFO((implicit ? "implicit" : "explicit") << " dynamics");
    Chain c(implicit, !implicit);
    c.nlp.finalize();
    nlp::StageStructure* ss = c.nlp.stage_structure();
    REQUIRE(ss != nullptr);
    CHECK(ss->explicit_dynamics() == !implicit);
    for (unsigned seed : {1u, 2u, 3u}) {
      const auto x = random_vector(Chain::n, seed);
      const auto lambda = random_vector(c.nlp.n_con(), seed + 10);
      const auto check = nlp::compare_stage_structure(c.nlp, x, 0.7, lambda);
      INFO("cost " << check.cost << " grad " << check.gradient << " g " << check.g << " jac "
                   << check.jacobian << " hess " << check.hessian);
      CHECK(check.partition);
      CHECK(check.notes.empty());
      CHECK(check.max_error() < 1e-14);
    }
    // The dynamics block: [A B | -I | dF/dp] at a point, against the formulas.
    auto blocks = ss->make_blocks();
    const std::vector<double> x = {0.3, -0.2, 0.5, 0.1, 0.4, -0.6, 0.7, 0.2, 1.5};
    REQUIRE(ss->eval_jacobians(x, blocks));
    const Eigen::MatrixXd& J = blocks[0].dynamics_jacobian;
    REQUIRE(J.rows() == 2);
    REQUIRE(J.cols() == 6);
    CHECK(J(0, 0) == 1.0);
    CHECK(J(0, 1) == Approx(1.5 * 0.5));             // p u
    CHECK(J(0, 2) == Approx(1.5 * -0.2));            // p x1
    CHECK(J(1, 1) == Approx(std::cos(-0.2) * 0.5));  // cos(x1) u
    CHECK(J(0, 5) == Approx(-0.2 * 0.5));            // x1 u
    CHECK(J(0, 3) == -1.0);
    CHECK(J(0, 4) == 0.0);
    CHECK(J(1, 3) == Approx(implicit ? 0.4 : 0.0));  // d(xn0 xn1)/d xn0 = xn1
    CHECK(J(1, 4) == Approx(implicit ? 0.1 - 1 : -1.0));
  }
}

TEST_CASE("stage structure: values, gradients and Hessians land in their stages", "[nlp][stages]") {
  Chain c;
  c.nlp.finalize();
  nlp::StageStructure* ss = c.nlp.stage_structure();
  REQUIRE(ss != nullptr);
  auto blocks = ss->make_blocks();
  const std::vector<double> x = {0.3, -0.2, 0.5, 0.1, 0.4, -0.6, 0.7, 0.2, 1.5};
  REQUIRE(ss->eval_values(x, blocks));
  CHECK(blocks[2].g[0] == Approx(0.7 * 0.2));
  CHECK(blocks[2].cost == Approx((0.7 - 1.5) * (0.7 - 1.5)));
  CHECK(blocks[1].cost == Approx(0.1 * 0.1 * -0.6 + 1.5 * 1.5 + 0.4 * 1.5));
  CHECK(blocks[0].dynamics[0] == Approx(0.3 + 1.5 * -0.2 * 0.5 - 0.1));
  std::vector<double> lambda(static_cast<std::size_t>(c.nlp.n_con()), 0.0);
  REQUIRE(ss->eval_hessians(x, 1.0, lambda, blocks));
  // sigma = 1, no multipliers: the cost's Hessian only. Stage 1: d2/dx0du = 2 x0, d2/dp2 = 2.
  const Eigen::MatrixXd& H = blocks[1].hessian;
  CHECK(H(0, 2) == Approx(2 * 0.1));
  CHECK(H(2, 0) == Approx(2 * 0.1));
  CHECK(H(5, 5) == Approx(2.0));
  CHECK(H(1, 5) == Approx(1.0));
  CHECK((H - H.transpose()).norm() == 0.0);
  // Evaluated again into the same blocks with other weights, every block equals a fresh
  // evaluation (the entries written before are cleared; the others stay zero).
  std::vector<double> lambda2(lambda.size());
  for (std::size_t i = 0; i < lambda2.size(); ++i) lambda2[i] = 0.3 - 0.2 * static_cast<double>(i);
  REQUIRE(ss->eval_hessians(x, 0.5, lambda2, blocks));
  auto fresh = ss->make_blocks();
  REQUIRE(ss->eval_hessians(x, 0.5, lambda2, fresh));
  for (std::size_t k = 0; k < blocks.size(); ++k) CHECK(blocks[k].hessian == fresh[k].hessian);
  // A non-finite second derivative is reported.
  std::vector<double> bad = lambda2;
  bad[0] = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(ss->eval_hessians(x, 0.5, bad, blocks));
}

TEST_CASE("stage structure: what does not fit is refused with a reason", "[nlp][stages]") {
  SECTION("no stages declared") {
    StagedProblem p(1);
    const VectorX z = sym::symbols("z", 1);
    const Expr c = z[0] * z[0];
    p.add_instance(p.add_block("cost", z, VectorX(0), &c, VectorX(0)), {0});
    p.finalize();
    CHECK(p.stage_structure() == nullptr);
    CHECK_THAT(p.stage_structure_error(), Catch::Matchers::Contains("no stages"));
  }
  SECTION("a row coupling u_0 and u_1") {
    Chain c;
    const VectorX z = sym::symbols("dt", 2);
    VectorX g(1);
    g[0] = z[1] - z[0];
    c.nlp.add_instance(c.nlp.add_block("dt_per_action", z, VectorX(0), nullptr, g),
                       {Chain::u(0), Chain::u(1)}, {}, {0}, {0});
    c.nlp.finalize();
    CHECK(c.nlp.stage_structure() == nullptr);
    CHECK_THAT(c.nlp.stage_structure_error(), Catch::Matchers::Contains("dt_per_action") &&
                                                  Catch::Matchers::Contains("row 7") &&
                                                  Catch::Matchers::Contains("stages 0 and 1"));
    CHECK_THROWS_AS(nlp::compare_stage_structure(c.nlp, random_vector(Chain::n, 1), 1,
                                                 random_vector(c.nlp.n_con(), 2)),
                    std::invalid_argument);
  }
  SECTION("a row coupling stages 0 and 2") {
    Chain c;
    const VectorX z = sym::symbols("z", 2);
    VectorX g(1);
    g[0] = z[1] - z[0];
    c.nlp.add_instance(c.nlp.add_block("link", z, VectorX(0), nullptr, g),
                       {Chain::x(0), Chain::x(2)}, {}, {0}, {0});
    c.nlp.finalize();
    CHECK(c.nlp.stage_structure() == nullptr);
    CHECK_THAT(c.nlp.stage_structure_error(), Catch::Matchers::Contains("stages 0 and 2"));
  }
  SECTION("stages that do not cover every variable") {
    StagedProblem p(3);
    const VectorX z = sym::symbols("z", 1);
    const Expr c = z[0] * z[0];
    p.add_instance(p.add_block("cost", z, VectorX(0), &c, VectorX(0)), {0});
    p.declare_stages({{{0, 1}, {1, 1}}}, {}, false);
    p.finalize();
    CHECK(p.stage_structure() == nullptr);
    CHECK_THAT(p.stage_structure_error(),
               Catch::Matchers::Contains("variable 2 belongs to no stage"));
  }
  SECTION("a variable in two stages") {
    StagedProblem p(2);
    const VectorX z = sym::symbols("z", 1);
    const Expr c = z[0] * z[0];
    p.add_instance(p.add_block("cost", z, VectorX(0), &c, VectorX(0)), {0});
    p.declare_stages({{{0, 2}, {}}, {{1, 1}, {}}}, {}, false);
    p.finalize();
    CHECK(p.stage_structure() == nullptr);
    CHECK_THAT(p.stage_structure_error(), Catch::Matchers::Contains("declared twice"));
  }
  SECTION("explicit dynamics promised but not kept: a logic error of the transcription") {
    Chain c(/*implicit=*/true, /*explicit_claim=*/true);
    CHECK_THROWS_AS(c.nlp.finalize(), std::logic_error);
  }
}

TEST_CASE("stage structure: non-finite values are reported", "[nlp][stages]") {
  Chain c;
  c.nlp.finalize();
  auto* ss = c.nlp.stage_structure();
  REQUIRE(ss != nullptr);
  auto blocks = ss->make_blocks();
  std::vector<double> x = random_vector(Chain::n, 4);
  x[Chain::p] = std::numeric_limits<double>::infinity();
  CHECK_FALSE(ss->eval_values(x, blocks));
  CHECK_FALSE(ss->eval_jacobians(x, blocks));
  auto wrong = blocks;
  wrong.pop_back();
  CHECK_THROWS_AS(ss->eval_values(random_vector(Chain::n, 4), wrong), std::invalid_argument);
}

TEST_CASE("stage structure: a moved problem keeps its view", "[nlp][stages]") {
  Chain c;
  c.nlp.finalize();
  StagedProblem moved(std::move(c.nlp));
  nlp::StageStructure* ss = moved.stage_structure();
  REQUIRE(ss != nullptr);
  const auto x = random_vector(Chain::n, 9);
  const auto lambda = random_vector(moved.n_con(), 10);
  const auto check = nlp::compare_stage_structure(moved, x, 1.0, lambda);
  CHECK(check.partition);
  CHECK(check.max_error() < 1e-14);
}
