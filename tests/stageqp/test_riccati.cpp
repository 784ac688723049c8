// RiccatiSolver against DenseKktSolver on seeded random stage QPs of every kind of row.
#include <algorithm>
#include <random>

#include <catch2/catch.hpp>

#include "belay/stageqp/dense.hpp"
#include "belay/stageqp/riccati.hpp"
#include "cart_dt.hpp"
#include "random_qp.hpp"

using namespace belay::stageqp;
using stageqp_test::random_matrix;
using stageqp_test::random_qp;
using stageqp_test::uniform_dims;

namespace {

double max_abs(const std::vector<Eigen::VectorXd>& v) {
  double m = 0;
  for (const auto& x : v)
    if (x.size() > 0) m = std::max(m, x.lpNorm<Eigen::Infinity>());
  return m;
}

// The largest difference of a and b relative to b's largest entry (at least 1).
double rel_diff(const QpSolution& a, const QpSolution& b) {
  double scale = 1.0;
  for (const auto* v : {&b.x, &b.u, &b.lambda, &b.nu}) scale = std::max(scale, max_abs(*v));
  if (b.p.size() > 0) scale = std::max(scale, b.p.lpNorm<Eigen::Infinity>());
  double d = 0;
  auto diff = [&d](const std::vector<Eigen::VectorXd>& x, const std::vector<Eigen::VectorXd>& y) {
    for (std::size_t i = 0; i < x.size(); ++i)
      if (x[i].size() > 0) d = std::max(d, (x[i] - y[i]).lpNorm<Eigen::Infinity>());
  };
  diff(a.x, b.x);
  diff(a.u, b.u);
  diff(a.lambda, b.lambda);
  diff(a.nu, b.nu);
  if (a.p.size() > 0) d = std::max(d, (a.p - b.p).lpNorm<Eigen::Infinity>());
  return d / scale;
}

// Both solvers factor qp (correct inertia expected), then solve three right-hand sides; the
// solutions agree to 1e-9 relative and satisfy the KKT conditions.
void check_against_dense(StageQp qp, unsigned seed, RiccatiOptions options = {}) {
  DenseKktSolver dense(qp);
  RiccatiSolver riccati(qp, options);
  const FactorInfo fd = dense.factor(qp);
  const FactorInfo fr = riccati.factor(qp);
  INFO("dense: " << fd.notes << " riccati: " << fr.notes);
  REQUIRE(fd.inertia == Inertia::correct);
  REQUIRE(fr.inertia == Inertia::correct);
  std::mt19937 rng(seed);
  QpSolution sd = make_solution(qp), sr = make_solution(qp);
  for (int rep = 0; rep < 3; ++rep) {
    if (rep > 0)
      for (int k = 0; k < qp.n_stages(); ++k) {
        qp[k].h = random_matrix(rng, static_cast<int>(qp[k].h.size()), 1);
        qp[k].b = random_matrix(rng, static_cast<int>(qp[k].b.size()), 1);
        qp[k].g = random_matrix(rng, static_cast<int>(qp[k].g.size()), 1);
      }
    dense.solve(qp, sd);
    riccati.solve(qp, sr);
    const double scale = std::max(1.0, std::max(max_abs(sd.x), max_abs(sd.lambda)));
    INFO("rhs " << rep << ": dense residual " << kkt_residual(qp, sd) << ", scale " << scale);
    CHECK(rel_diff(sr, sd) < 1e-9);
    CHECK(kkt_residual(qp, sr) < 1e-9 * scale);
  }
}

// Rows of stage k that involve only its state (no rank in u): random coefficients on x.
void state_rows(StageQp& qp, int k, std::mt19937& rng) {
  const auto& d = qp.dims(k);
  qp[k].G.setZero();
  qp[k].G.leftCols(d.nx) = random_matrix(rng, d.ng, d.nx);
}

}  // namespace

TEST_CASE("Riccati = dense: no hard rows", "[stageqp][riccati]") {
  check_against_dense(random_qp(uniform_dims(10, 4, 2, 0, 0), 0, 11), 1);
  check_against_dense(random_qp(uniform_dims(6, 3, 5, 0, 0), 0, 12), 2);  // nu > nx
}

TEST_CASE("Riccati = dense: K = 1", "[stageqp][riccati]") {
  check_against_dense(random_qp(uniform_dims(1, 3, 2, 0, 0), 0, 13), 3);
  check_against_dense(random_qp(uniform_dims(1, 3, 2, 1, 1), 1, 14), 4);
}

TEST_CASE("Riccati = dense: equality rows in u", "[stageqp][riccati]") {
  StageQp qp = random_qp(uniform_dims(8, 4, 3, 2, 0), 0, 15);
  RiccatiSolver r(qp);
  REQUIRE(r.factor(qp).inertia == Inertia::correct);
  CHECK(r.control_rank(3) == 2);
  CHECK(r.pushed_rows(3) == 0);
  check_against_dense(qp, 5);
  // As many rows as controls: every control is fixed by its rows (also with a state large
  // enough for Eigen's blocked products).
  check_against_dense(random_qp(uniform_dims(5, 3, 2, 2, 0), 0, 16), 6);
  StageQp big = random_qp(uniform_dims(4, 60, 2, 2, 0), 0, 16);
  for (int k = 0; k < 4; ++k) {
    big[k].G.middleCols(60, 2).setIdentity();
    big[k].G.leftCols(60) *= 0.1;
  }
  check_against_dense(big, 6);
}

TEST_CASE("Riccati = dense: state constraints pushed back one and several stages",
          "[stageqp][riccati]") {
  std::mt19937 rng(17);
  // One state row at stage 4 (nu = 2): absorbed by u_3.
  auto dims = uniform_dims(8, 4, 2, 0, 0);
  dims[4].ng = 1;
  StageQp qp = random_qp(dims, 0, 18);
  state_rows(qp, 4, rng);
  RiccatiSolver r(qp);
  REQUIRE(r.factor(qp).inertia == Inertia::correct);
  CHECK(r.pushed_rows(4) == 1);
  CHECK(r.pushed_rows(3) == 0);
  CHECK(r.control_rank(3) == 1);
  check_against_dense(qp, 7);

  // Three state rows at stage 6 with nu = 1: pushed back over three stages.
  dims = uniform_dims(9, 4, 1, 0, 0);
  dims[6].ng = 3;
  dims[2].ng = 1;  // and a mixed row (rank in u) on the way
  qp = random_qp(dims, 0, 19);
  state_rows(qp, 6, rng);
  RiccatiSolver r2(qp);
  REQUIRE(r2.factor(qp).inertia == Inertia::correct);
  CHECK(r2.pushed_rows(6) == 3);
  CHECK(r2.pushed_rows(5) == 2);
  CHECK(r2.pushed_rows(4) == 1);
  CHECK(r2.pushed_rows(3) == 0);
  check_against_dense(qp, 8);

  // State rows mixed with rows in u at the same stage (the LU separates them).
  dims = uniform_dims(6, 5, 3, 0, 0);
  dims[3].ng = 4;
  qp = random_qp(dims, 0, 20);
  qp[3].G.block(0, 5, 2, 3).setZero();  // rows 0, 1: state only; rows 2, 3: rank in u
  RiccatiSolver r3(qp);
  REQUIRE(r3.factor(qp).inertia == Inertia::correct);
  CHECK(r3.control_rank(3) == 2);
  CHECK(r3.pushed_rows(3) == 2);
  check_against_dense(qp, 9);
}

TEST_CASE("Riccati = dense: fixed initial state and a terminal constraint", "[stageqp][riccati]") {
  auto dims = uniform_dims(10, 4, 2, 0, 3);
  dims[0].ng = 4;
  StageQp qp = random_qp(dims, 0, 21);
  qp[0].G.setZero();
  qp[0].G.leftCols(4).setIdentity();  // x_0 = -g_0
  std::mt19937 rng(22);
  state_rows(qp, 10, rng);  // 3 rows on x_K
  RiccatiSolver r(qp);
  REQUIRE(r.factor(qp).inertia == Inertia::correct);
  CHECK(r.pushed_rows(0) == 4);
  CHECK(r.pushed_rows(10) == 0);  // the terminal rows are a border, not pushed back
  CHECK(r.bordered_rows() == 3);
  check_against_dense(qp, 10);
  // Pushed back instead, they are eliminated over the last stages; the same solution.
  RiccatiSolver pushed(qp, RiccatiOptions{.border_last_rows = false});
  REQUIRE(pushed.factor(qp).inertia == Inertia::correct);
  CHECK(pushed.pushed_rows(10) == 3);
  CHECK(pushed.bordered_rows() == 0);
  QpSolution sb = make_solution(qp), sp = make_solution(qp);
  r.solve(qp, sb);
  pushed.solve(qp, sp);
  CHECK(rel_diff(sb, sp) < 1e-10);
  // With the initial state fixed the solution's x_0 is -g_0 exactly (to rounding).
  QpSolution s = make_solution(qp);
  r.solve(qp, s);
  CHECK((s.x[0] + qp[0].g).lpNorm<Eigen::Infinity>() < 1e-12);
}

TEST_CASE("Riccati: the last stage's rows as a border", "[stageqp][riccati]") {
  SECTION("accurate where pushing them back loses digits (B1's structure, N = 400)") {
    // Pushed back, the fixed final state is eliminated through pivots of order dt^3, and the
    // multipliers lose about as many digits (docs/stageqp.md); as a border they keep them.
    const StageQp qp = belay::stageqp::bench::make_cart_dt(400, 4);
    RiccatiSolver border(qp), pushed(qp, RiccatiOptions{.border_last_rows = false});
    REQUIRE(border.factor(qp).inertia == Inertia::correct);
    REQUIRE(pushed.factor(qp).inertia == Inertia::correct);
    CHECK(border.bordered_rows() == 4);
    QpSolution sb = make_solution(qp), sp = make_solution(qp);
    border.solve(qp, sb);
    pushed.solve(qp, sp);
    double scale = 1.0;
    for (const auto* v : {&sb.x, &sb.u, &sb.lambda, &sb.nu}) scale = std::max(scale, max_abs(*v));
    const double rb = kkt_residual(qp, sb) / scale, rp = kkt_residual(qp, sp) / scale;
    INFO("relative residual: border " << rb << ", pushed back " << rp);
    CHECK(rb < 1e-12);
    CHECK(rp > 100 * rb);
  }
  SECTION("rows on x_K and p, several right-hand sides: equal to the dense solve") {
    auto dims = uniform_dims(8, 3, 2, 1, 2);
    dims[0].ng = 3;
    StageQp qp = random_qp(dims, 1, 23);
    qp[0].G.setZero();
    qp[0].G.leftCols(3).setIdentity();
    RiccatiSolver r(qp);
    REQUIRE(r.factor(qp).inertia == Inertia::correct);
    CHECK(r.bordered_rows() == 2);
    check_against_dense(qp, 11);
  }
  SECTION("a last stage that is convex only with its rows: the recursion pushes them back") {
    // H_K = -10 I on x_K, every entry of x_K fixed: the KKT matrix has the right inertia, the
    // recursion without the rows does not (R + B' H_K B < 0), so factor() falls back.
    auto dims = uniform_dims(5, 3, 3, 0, 3);
    StageQp qp = random_qp(dims, 0, 24);
    qp[5].H = -10.0 * Eigen::MatrixXd::Identity(3, 3);
    qp[5].G.setIdentity();
    RiccatiSolver r(qp);
    REQUIRE(r.factor(qp).inertia == Inertia::correct);
    CHECK(r.bordered_rows() == 0);
    CHECK(r.pushed_rows(5) == 3);
    check_against_dense(qp, 12);
  }
}

TEST_CASE("Riccati: weak state rows as a border", "[stageqp][riccati][border]") {
  // Two state rows at stage 5 that the controls of stage 4 reach only through B_4 * 1e-4 (a
  // foot put on the wall, reached through dt^2): pushed back they are eliminated through pivots
  // of that order; with weak_row_tol they get their multipliers from the Schur complement.
  std::mt19937 rng(41);
  auto dims = uniform_dims(8, 4, 2, 0, 1);
  dims[5].ng = 2;
  dims[2].ng = 1;  // a row in u on the way
  for (const int np : {0, 1}) {
    INFO("np = " << np);
    StageQp qp = random_qp(dims, np, 42);
    state_rows(qp, 5, rng);
    qp[4].B *= 1e-4;
    RiccatiSolver plain(qp), weak(qp, RiccatiOptions{.weak_row_tol = 1e-2});
    REQUIRE(plain.factor(qp).inertia == Inertia::correct);
    REQUIRE(weak.factor(qp).inertia == Inertia::correct);
    CHECK(plain.weak_border_rows() == 0);
    CHECK(plain.pushed_rows(5) == 2);
    CHECK(weak.weak_border_rows() == 2);
    CHECK(weak.pushed_rows(5) == 0);   // kept out of the recursion
    CHECK(weak.bordered_rows() == 1);  // the last stage's row, a border as well
    // A tolerance below their weakness (about 1e-4) keeps them in the recursion.
    RiccatiSolver strict(qp, RiccatiOptions{.weak_row_tol = 1e-6});
    REQUIRE(strict.factor(qp).inertia == Inertia::correct);
    CHECK(strict.weak_border_rows() == 0);
    {
      INFO("weak rows bordered");
      check_against_dense(qp, 43, RiccatiOptions{.weak_row_tol = 1e-2});
    }
    {
      INFO("weak rows bordered, last rows pushed");
      check_against_dense(qp, 44, RiccatiOptions{.border_last_rows = false, .weak_row_tol = 1e-2});
    }
    // Pushed back (the default) the rows are eliminated through those pivots: the solution is
    // right to about 1e-7 only, and the border is at least ten times closer to the dense one.
    {
      DenseKktSolver dense(qp);
      REQUIRE(dense.factor(qp).inertia == Inertia::correct);
      QpSolution sd = make_solution(qp), sp = make_solution(qp), sw = make_solution(qp);
      dense.solve(qp, sd);
      plain.solve(qp, sp);
      weak.solve(qp, sw);
      const double e_pushed = rel_diff(sp, sd), e_border = rel_diff(sw, sd);
      INFO("pushed back: " << e_pushed << ", border: " << e_border);
      CHECK(e_pushed < 1e-5);
      CHECK(e_border < 0.1 * e_pushed);
    }
    // The same state directions at stage 4 (a holonomic constraint at every node): the rows
    // of stage 5 are not new there and stay in the recursion.
    StageQp with4(
        [&] {
          auto d = dims;
          d[4].ng = 2;
          return d;
        }(),
        np);
    for (int k = 0; k < with4.n_stages(); ++k) {
      const int ng = with4.dims(k).ng;
      with4[k].H = qp[k].H, with4[k].h = qp[k].h;
      with4[k].A = qp[k].A, with4[k].B = qp[k].B, with4[k].P = qp[k].P, with4[k].b = qp[k].b;
      if (k != 4) {
        with4[k].G = qp[k].G, with4[k].g = qp[k].g;
      } else {
        with4[4].G.setZero();
        with4[4].G.leftCols(4) = 2.0 * qp[5].G.leftCols(4);
        with4[4].g = random_matrix(rng, ng, 1);
      }
    }
    RiccatiSolver covered(with4, RiccatiOptions{.weak_row_tol = 1e-2}), as_before(with4);
    REQUIRE(covered.factor(with4).inertia == Inertia::correct);
    REQUIRE(as_before.factor(with4).inertia == Inertia::correct);
    CHECK(covered.weak_border_rows() == 0);
    QpSolution a = make_solution(with4), b = make_solution(with4);
    covered.solve(with4, a);
    as_before.solve(with4, b);
    CHECK(rel_diff(a, b) == 0.0);  // the same factorization, bit for bit
  }
}

TEST_CASE("Riccati = dense: global parameters np = 1 and 2", "[stageqp][riccati]") {
  for (int np : {1, 2}) {
    INFO("np = " << np);
    check_against_dense(random_qp(uniform_dims(7, 3, 2, 0, 0), np, 30 + np), 11);
    // Rows on p too: random rows (rank in u), a state-and-p row at stage 3, a terminal row.
    auto dims = uniform_dims(7, 3, 2, 1, 1);
    dims[3].ng = 2;
    StageQp qp = random_qp(dims, np, 40 + np);
    qp[3].G.middleCols(3, 2).setZero();  // stage 3's rows involve x_3 and p only
    check_against_dense(qp, 12);
    // Fixed initial state: then p is determined by the rest.
    dims = uniform_dims(7, 3, 2, 0, 0);
    dims[0].ng = 3;
    qp = random_qp(dims, np, 50 + np);
    qp[0].G.setZero();
    qp[0].G.leftCols(3).setIdentity();
    check_against_dense(qp, 13);
  }
}

TEST_CASE("Riccati = dense: nx and nu vary per stage", "[stageqp][riccati]") {
  std::vector<StageDims> dims = {{3, 2, 1}, {5, 1, 0}, {2, 3, 2}, {4, 2, 1}, {1, 1, 0}, {3, 0, 1}};
  check_against_dense(random_qp(dims, 0, 60), 14);
  check_against_dense(random_qp(dims, 2, 61), 15);
  // No state at stage 0, no control in the middle.
  check_against_dense(random_qp({{0, 2, 1}, {3, 0, 1}, {3, 2, 0}, {2, 0, 1}}, 0, 64), 18);
  check_against_dense(random_qp({{0, 2, 0}, {3, 0, 0}, {3, 2, 1}, {2, 0, 0}}, 1, 65), 19);
  // A state row at the stage with nx = 1 after a stage with nu = 3.
  dims[4].ng = 1;
  StageQp qp = random_qp(dims, 1, 62);
  std::mt19937 rng(63);
  state_rows(qp, 4, rng);
  check_against_dense(qp, 16);
}

TEST_CASE("Riccati = dense: controls that do not enter the dynamics", "[stageqp][riccati]") {
  // Zero columns of B, as the rappelling model's contact forces, which act through the stage
  // rows only, and a stage whose controls do not enter the dynamics at all. With rows in u,
  // state rows pushed back into such stages, a border, and np = 0 and 1.
  for (const int np : {0, 1}) {
    INFO("np = " << np);
    auto dims = uniform_dims(8, 4, 5, 2, 2);
    StageQp qp = random_qp(dims, np, 80 + np);
    std::mt19937 rng(90 + np);
    for (int k = 0; k < qp.n_stages() - 1; ++k) {
      qp[k].B.col(1).setZero();
      qp[k].B.col(4).setZero();
      if (k == 3) qp[k].B.setZero();  // no control enters at all
    }
    state_rows(qp, 5, rng);
    state_rows(qp, 8, rng);
    check_against_dense(qp, 27 + np);
  }
}

TEST_CASE("Riccati and dense both report dependent rows as rank_deficient", "[stageqp][riccati]") {
  std::mt19937 rng(70);
  auto expect = [](const StageQp& qp, int stage) {
    DenseKktSolver dense(qp);
    RiccatiSolver riccati(qp);
    CHECK(dense.factor(qp).inertia == Inertia::rank_deficient);
    const FactorInfo fr = riccati.factor(qp);
    INFO(fr.notes);
    CHECK(fr.inertia == Inertia::rank_deficient);
    if (stage >= 0) CHECK(fr.stage == stage);
    CHECK(riccati.bordered_rows() == 0);  // a border is kept only when the factorization is
    QpSolution s = make_solution(qp);
    CHECK_THROWS_AS(riccati.solve(qp, s), std::logic_error);
  };
  // Duplicated rows with rank in u.
  StageQp qp = random_qp(uniform_dims(5, 3, 3, 2, 0), 0, 71);
  qp[2].G.row(1) = qp[2].G.row(0);
  expect(qp, -1);
  // Duplicated state rows.
  auto dims = uniform_dims(5, 3, 2, 0, 0);
  dims[3].ng = 2;
  qp = random_qp(dims, 0, 72);
  state_rows(qp, 3, rng);
  qp[3].G.row(1) = 2.0 * qp[3].G.row(0);
  expect(qp, -1);
  // More terminal rows than states: rank_deficient at the last stage.
  qp = random_qp(uniform_dims(4, 3, 2, 0, 4), 0, 73);
  state_rows(qp, 4, rng);
  expect(qp, 4);
  // Two dependent terminal rows: the border's Schur complement is singular, and pushed back they
  // combine into a null row at the stage before.
  std::mt19937 rng25(25);
  qp = random_qp(uniform_dims(5, 3, 2, 0, 2), 0, 26);
  state_rows(qp, 5, rng25);
  qp[5].G.row(1) = -3.0 * qp[5].G.row(0);
  expect(qp, 4);
  // A fixed initial state and a row on x_0 again.
  dims = uniform_dims(4, 3, 2, 0, 0);
  dims[0].ng = 4;
  qp = random_qp(dims, 0, 74);
  qp[0].G.setZero();
  qp[0].G.leftCols(3).setIdentity();
  qp[0].G(3, 1) = 1.0;
  expect(qp, 0);
  // Two rows on the one control of a stage without states: the second is left with no column
  // at all (found by fuzz/stageqp_fuzzer.cpp: the null-row test took the maximum of an empty
  // row, an assertion in Eigen and undefined in a release build).
  qp = random_qp({{0, 1, 2}, {2, 1, 0}, {2, 0, 0}}, 0, 75);
  expect(qp, 0);
}

TEST_CASE("Riccati and dense agree on the inertia of non-convex QPs", "[stageqp][riccati]") {
  // A clearly non-convex stage.
  StageQp qp = random_qp(uniform_dims(6, 3, 2, 0, 0), 0, 80);
  qp[2].H(3, 3) = -50.0;
  DenseKktSolver dense(qp);
  RiccatiSolver riccati(qp);
  CHECK(dense.factor(qp).inertia == Inertia::not_positive_definite);
  const FactorInfo fr = riccati.factor(qp);
  CHECK(fr.inertia == Inertia::not_positive_definite);
  CHECK(fr.stage == 2);

  // Negative curvature in directions the rows fix does not matter: H_uu = -I with u fixed.
  // (The rows fix u = -g - G_x x with G_u = I, so the closed loop A + B Y stays tame: with random
  // G_u it can grow like 1e3 over six stages, and the recursion's rounding with its square.)
  qp = random_qp(uniform_dims(6, 3, 2, 2, 0), 0, 81);
  for (int k = 0; k < 6; ++k) {
    qp[k].G.middleCols(3, 2).setIdentity();
    qp[k].G.leftCols(3) *= 0.2;
  }
  qp[3].H.block(3, 3, 2, 2) = -Eigen::MatrixXd::Identity(2, 2);
  qp[3].H.block(0, 3, 3, 2).setZero();
  qp[3].H.block(3, 0, 2, 3).setZero();
  check_against_dense(qp, 17);

  // Random indefinite shifts: whatever the dense eigenvalues say, the recursion says the same.
  int correct = 0, not_pd = 0;
  for (unsigned seed = 0; seed < 60; ++seed) {
    std::mt19937 rng(seed);
    auto dims = uniform_dims(4, 3, 2, seed % 2, 1);
    dims[2].ng = seed % 3 == 0 ? 1 : 0;
    StageQp q = random_qp(dims, static_cast<int>(seed % 3 == 1), 1000 + seed);
    if (dims[2].ng > 0) state_rows(q, 2, rng);
    std::uniform_int_distribution<int> stage(0, 4);
    std::uniform_real_distribution<double> shift(0.0, 3.0);
    for (int j = 0; j < 2; ++j) {
      auto& H = q[stage(rng)].H;
      H.diagonal().array() -= shift(rng);
    }
    DenseKktSolver d(q);
    RiccatiSolver r(q);
    const Inertia id = d.factor(q).inertia;
    const Inertia ir = r.factor(q).inertia;
    INFO("seed " << seed);
    CHECK(id == ir);
    (id == Inertia::correct ? correct : not_pd) += 1;
    if (id == Inertia::correct && ir == Inertia::correct) {
      QpSolution sd = make_solution(q), sr = make_solution(q);
      d.solve(q, sd);
      r.solve(q, sr);
      CHECK(rel_diff(sr, sd) < 1e-8);
    }
  }
  // The sweep exercised both answers.
  CHECK(correct > 5);
  CHECK(not_pd > 5);
}

TEST_CASE("Riccati: expect_wrong_inertia() changes no verdict and no solution",
          "[stageqp][riccati]") {
  // The same QP factored by a solver told to expect the wrong inertia and by one not told:
  // the same verdict at the same stage, the same border, bitwise the same solution.
  auto same = [](StageQp& q) {
    RiccatiSolver plain(q), hinted(q);
    hinted.expect_wrong_inertia();
    const FactorInfo fp = plain.factor(q), fh = hinted.factor(q);
    INFO("plain: " << fp.notes << " hinted: " << fh.notes);
    CHECK(fh.inertia == fp.inertia);
    CHECK(fh.stage == fp.stage);
    CHECK(hinted.bordered_rows() == plain.bordered_rows());
    if (fp.inertia == Inertia::correct && fh.inertia == Inertia::correct) {
      QpSolution sp = make_solution(q), sh = make_solution(q);
      plain.solve(q, sp);
      hinted.solve(q, sh);
      CHECK(rel_diff(sh, sp) == 0.0);
    }
    return fp.inertia;
  };
  SECTION("convex only with the last stage's rows: the hint does not make it fail") {
    auto dims = uniform_dims(5, 3, 3, 0, 3);
    StageQp qp = random_qp(dims, 0, 24);
    qp[5].H = -10.0 * Eigen::MatrixXd::Identity(3, 3);
    qp[5].G.setIdentity();
    CHECK(same(qp) == Inertia::correct);
  }
  SECTION("convex with a border: the hint costs a recursion, the border is still used") {
    auto dims = uniform_dims(6, 3, 2, 1, 2);
    StageQp qp = random_qp(dims, 1, 25);
    CHECK(same(qp) == Inertia::correct);
    RiccatiSolver r(qp);
    r.expect_wrong_inertia();
    REQUIRE(r.factor(qp).inertia == Inertia::correct);
    CHECK(r.bordered_rows() == 2);
  }
  SECTION("the dense solver takes the hint and ignores it") {
    auto dims = uniform_dims(4, 3, 2, 1, 2);
    StageQp qp = random_qp(dims, 0, 26);
    DenseKktSolver plain(qp), hinted(qp);
    hinted.expect_wrong_inertia();
    CHECK(hinted.factor(qp).inertia == plain.factor(qp).inertia);
    qp[2].H.diagonal().array() -= 50.0;  // not convex: the same verdict either way
    hinted.expect_wrong_inertia();
    CHECK(hinted.factor(qp).inertia == Inertia::not_positive_definite);
    CHECK(plain.factor(qp).inertia == Inertia::not_positive_definite);
  }
  SECTION("random indefinite shifts, last-stage rows, rows pushed back") {
    int correct = 0, not_pd = 0;
    for (unsigned seed = 0; seed < 60; ++seed) {
      std::mt19937 rng(seed);
      auto dims = uniform_dims(5, 3, 2, seed % 2, 1 + seed % 3);
      dims[2].ng = seed % 3 == 0 ? 1 : 0;
      StageQp q = random_qp(dims, static_cast<int>(seed % 3 == 1), 2000 + seed);
      if (dims[2].ng > 0) state_rows(q, 2, rng);
      std::uniform_int_distribution<int> stage(0, 5);
      std::uniform_real_distribution<double> shift(0.0, 3.0);
      for (int j = 0; j < 2; ++j) q[stage(rng)].H.diagonal().array() -= shift(rng);
      INFO("seed " << seed);
      (same(q) == Inertia::correct ? correct : not_pd) += 1;
    }
    CHECK(correct > 5);
    CHECK(not_pd > 5);
  }
}

TEST_CASE("RiccatiSolver rejects bad input", "[stageqp][riccati]") {
  const StageQp qp = random_qp(uniform_dims(3, 2, 1, 0, 0), 0, 90);
  CHECK_THROWS_WITH(RiccatiSolver({{2, 1, 0}, {2, 1, 0}}, 0), Catch::Contains("last stage"));
  RiccatiOptions bad;
  bad.rank_tol = -1;
  CHECK_THROWS_WITH(RiccatiSolver(qp, bad), Catch::Contains("rank_tol"));
  RiccatiSolver r(qp);
  const StageQp other = random_qp(uniform_dims(3, 2, 2, 0, 0), 0, 90);
  CHECK_THROWS_WITH(r.factor(other), Catch::Contains("stage 0"));
  QpSolution s = make_solution(qp);
  CHECK_THROWS_AS(r.solve(qp, s), std::logic_error);  // not factored yet
  REQUIRE(r.factor(qp).inertia == Inertia::correct);
  QpSolution wrong = make_solution(other);
  CHECK_THROWS_WITH(r.solve(qp, wrong), Catch::Contains("u[0]"));
  CHECK_THROWS_AS(r.pushed_rows(4), std::out_of_range);
}

TEST_CASE("RiccatiOptions: rank_tol decides which rows have rank in u, pivot_tol what is PD",
          "[stageqp][riccati]") {
  // One row at stage 2 whose u coefficients are 1e-6 of its x coefficients.
  auto dims = uniform_dims(4, 3, 2, 0, 0);
  dims[2].ng = 1;
  StageQp qp = random_qp(dims, 0, 95);
  qp[2].G.middleCols(3, 2) *= 1e-6;
  RiccatiSolver sharp(qp);  // rank_tol = 1e-10: u_2 takes the row
  REQUIRE(sharp.factor(qp).inertia == Inertia::correct);
  CHECK(sharp.control_rank(2) == 1);
  CHECK(sharp.pushed_rows(2) == 0);
  RiccatiOptions coarse;
  coarse.rank_tol = 1e-4;  // the small coefficients do not count: the row is pushed back
  RiccatiSolver blunt(qp, coarse);
  REQUIRE(blunt.factor(qp).inertia == Inertia::correct);
  CHECK(blunt.control_rank(2) == 0);
  CHECK(blunt.pushed_rows(2) == 1);

  // Two controls that enter nothing, with curvature [1 1; 1 1 + 5e-16]: the second pivot is
  // 4.4e-16 of its diagonal in floating point (2 eps), zero to the default pivot_tol (5e-16 per
  // elimination step, 1e-15 at the second pivot), positive to pivot_tol = 0.
  qp = random_qp(uniform_dims(3, 3, 2, 0, 0), 0, 96);
  qp[2].H.middleRows(3, 2).setZero();
  qp[2].H.middleCols(3, 2).setZero();
  qp[2].H.block(3, 3, 2, 2).setOnes();
  qp[2].H(4, 4) += 5e-16;
  qp[2].B.setZero();
  RiccatiSolver strict(qp);
  const FactorInfo fs = strict.factor(qp);
  CHECK(fs.inertia == Inertia::not_positive_definite);
  CHECK(fs.stage == 2);
  RiccatiOptions lax;
  lax.pivot_tol = 0;
  RiccatiSolver loose(qp, lax);
  CHECK(loose.factor(qp).inertia == Inertia::correct);
}

TEST_CASE("RiccatiOptions: lu_pivot_threshold keeps a control at its bound a free coordinate",
          "[stageqp][riccati]") {
  // Stage 1: one row 2 u_0 + u_1 + u_2 + (x part) = g, and u_0 pressed against a bound (a barrier
  // term of 1e17 on its diagonal, as at the end of a solve). Eliminating u_0 through the row (its
  // entry is the largest) puts 1e17/4 into every entry of the reduced Hessian of (u_1, u_2), whose
  // second pivot, O(1), is then the difference of 2.5e16-sized terms (4e-17 of its diagonal, below
  // its round-off and pivot_tol): the inertia test fails on a convex QP. Pivoting on u_1 (the
  // largest entry over sqrt(curvature) among those of at least lu_pivot_threshold of the largest)
  // leaves the 1e16 on u_0's own diagonal.
  auto dims = uniform_dims(3, 3, 3, 0, 0);
  dims[1].ng = 1;
  StageQp qp = random_qp(dims, 0, 98);
  qp[1].G(0, 3) = 2.0;
  qp[1].G(0, 4) = 1.0;
  qp[1].G(0, 5) = 1.0;
  qp[1].H(3, 3) += 1e17;
  RiccatiOptions magnitude;
  magnitude.lu_pivot_threshold = 1;
  RiccatiSolver largest(qp, magnitude);
  const FactorInfo fl = largest.factor(qp);
  INFO(fl.notes);
  CHECK(fl.inertia == Inertia::not_positive_definite);
  CHECK(fl.stage == 1);
  CHECK(largest.control_rank(1) == 1);  // the row was eliminated (through u_0), not pushed
  RiccatiSolver weighted(qp);           // the default threshold, 0.1
  REQUIRE(weighted.factor(qp).inertia == Inertia::correct);
  CHECK(weighted.control_rank(1) == 1);
  // The solve's KKT residual, relative to the solution's size.
  QpSolution sw = make_solution(qp);
  weighted.solve(qp, sw);
  const double scale = std::max(1.0, std::max(max_abs(sw.x), max_abs(sw.lambda)));
  CHECK(kkt_residual(qp, sw) < 1e-9 * scale);
  // And against the dense solver where its eigenvalue test can judge (bound term 1e4): the
  // weighted choice gives the same solution as the magnitude choice and as dense.
  qp[1].H(3, 3) -= 1e17 - 1e4;
  RiccatiSolver largest4(qp, magnitude);
  REQUIRE(largest4.factor(qp).inertia == Inertia::correct);
  check_against_dense(qp, 99);
  RiccatiOptions tight;
  tight.lu_pivot_threshold = 1e-3;
  check_against_dense(qp, 100, tight);
  RiccatiOptions bad;
  bad.lu_pivot_threshold = 0;
  CHECK_THROWS_WITH(RiccatiSolver(qp, bad), Catch::Contains("lu_pivot_threshold"));
}

TEST_CASE("DenseOptions: zero_tol decides which eigenvalues are zero", "[stageqp][dense]") {
  // Two controls that enter nothing, with curvature [1 1; 1 1 + 1e-13]: an eigenvalue of 5e-14
  // (the equilibration leaves it: both rows' largest entries are 1).
  StageQp qp = random_qp(uniform_dims(1, 2, 2, 0, 0), 0, 97);
  qp[0].H.setZero();
  qp[0].H.topLeftCorner(2, 2).setIdentity();
  qp[0].H.block(2, 2, 2, 2).setOnes();
  qp[0].H(3, 3) += 1e-13;
  qp[0].B.setZero();
  DenseKktSolver strict(qp);
  CHECK(strict.factor(qp).inertia == Inertia::not_positive_definite);
  CHECK(strict.inertia().zero == 1);
  DenseOptions lax;
  lax.zero_tol = 0;
  DenseKktSolver loose(qp, lax);
  CHECK(loose.factor(qp).inertia == Inertia::correct);
  CHECK(loose.inertia().positive == qp.n_var());
}

TEST_CASE("Riccati: rows of very different scales (the LU equilibrates them)",
          "[stageqp][riccati]") {
  // Stage 2's first row times 1e12: unequilibrated, rank_tol * 1e12 would call the second row's
  // pivot zero and drop its u part.
  auto dims = uniform_dims(5, 3, 3, 0, 0);
  dims[2].ng = 2;
  StageQp qp = random_qp(dims, 0, 110);
  qp[2].G.row(0) *= 1e12;
  qp[2].g(0) *= 1e12;
  RiccatiSolver r(qp);
  REQUIRE(r.factor(qp).inertia == Inertia::correct);
  CHECK(r.control_rank(2) == 2);
  DenseKktSolver dense(qp);
  REQUIRE(dense.factor(qp).inertia == Inertia::correct);
  QpSolution sd = make_solution(qp), sr = make_solution(qp);
  dense.solve(qp, sd);
  r.solve(qp, sr);
  CHECK(rel_diff(sr, sd) < 1e-9);
  // kkt_residual is absolute: the 1e12 row's residual is rounding of 1e12-sized terms.
  CHECK(kkt_residual(qp, sr) < 1e-12 * 1e12);
}

TEST_CASE("Both solvers' tests are independent of the variables' scales", "[stageqp]") {
  // An IPM's barrier terms make Hessian diagonals span many orders of magnitude: scale the
  // variables of a QP by 1e-5..1e5 (H -> S H S, the rows' columns likewise) and both solvers
  // still find the inertia correct, with the same (scaled back) solution.
  auto dims = uniform_dims(5, 3, 2, 1, 1);
  dims[2].ng = 2;
  StageQp qp = random_qp(dims, 1, 98);
  qp[2].G.middleCols(3, 2).setZero();
  StageQp scaled = qp;
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> expo(-5.0, 5.0);
  std::vector<Eigen::VectorXd> sx, su;
  Eigen::VectorXd sp(1);
  sp(0) = std::pow(10.0, expo(rng));
  for (int k = 0; k < qp.n_stages(); ++k) {
    sx.emplace_back(qp.dims(k).nx);
    su.emplace_back(qp.dims(k).nu);
    for (auto* v : {&sx.back(), &su.back()})
      for (Eigen::Index i = 0; i < v->size(); ++i) (*v)(i) = std::pow(10.0, expo(rng));
  }
  for (int k = 0; k < qp.n_stages(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    Eigen::VectorXd s(sx[i].size() + su[i].size() + 1);
    s << sx[i], su[i], sp;
    scaled[k].H = s.asDiagonal() * qp[k].H * s.asDiagonal();
    scaled[k].h = s.asDiagonal() * qp[k].h;
    scaled[k].G = qp[k].G * s.asDiagonal();
    if (k + 1 < qp.n_stages()) {  // x_{k+1} = S_{k+1} x'_{k+1}: divide the dynamics row by it
      const Eigen::VectorXd inv = sx[i + 1].cwiseInverse();
      scaled[k].A = inv.asDiagonal() * qp[k].A * sx[i].asDiagonal();
      scaled[k].B = inv.asDiagonal() * qp[k].B * su[i].asDiagonal();
      scaled[k].P = inv.asDiagonal() * qp[k].P * sp.asDiagonal();
      scaled[k].b = inv.asDiagonal() * qp[k].b;
    }
  }
  DenseKktSolver dense(scaled);
  RiccatiSolver riccati(scaled);
  REQUIRE(dense.factor(scaled).inertia == Inertia::correct);
  REQUIRE(riccati.factor(scaled).inertia == Inertia::correct);
  RiccatiSolver ref(qp);
  REQUIRE(ref.factor(qp).inertia == Inertia::correct);
  QpSolution a = make_solution(qp), b = make_solution(qp), c = make_solution(qp);
  ref.solve(qp, a);
  riccati.solve(scaled, b);
  dense.solve(scaled, c);
  for (int k = 0; k < qp.n_stages(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    const double tol = 1e-6 * std::max(1.0, a.x[i].norm());
    CHECK((sx[i].cwiseProduct(b.x[i]) - a.x[i]).norm() < tol);
    CHECK((sx[i].cwiseProduct(c.x[i]) - a.x[i]).norm() < tol);
  }
}

TEST_CASE("RiccatiSolver::solve reads only the right-hand side of the QP it is given",
          "[stageqp][riccati]") {
  // Iterative refinement passes its residuals in a QP whose matrices are not set (all zero):
  // the solve must take the dynamics and the border rows from the factorization. Every path:
  // rows or none, a border or none, p or none.
  const int np = GENERATE(0, 1);
  const int ng = GENERATE(0, 1);
  const int ng_last = GENERATE(0, 2);
  const auto dims = uniform_dims(10, 5, 3, ng, ng_last);
  StageQp qp = random_qp(dims, np, 8);
  RiccatiSolver solver(qp);
  REQUIRE(solver.factor(qp).inertia == Inertia::correct);
  REQUIRE(solver.bordered_rows() == ng_last);
  StageQp vectors_only(dims, np);
  for (int k = 0; k < qp.n_stages(); ++k) {
    vectors_only[k].h = qp[k].h;
    vectors_only[k].b = qp[k].b;
    vectors_only[k].g = qp[k].g;
  }
  QpSolution s = make_solution(qp), t = make_solution(qp);
  solver.solve(qp, s);
  solver.solve(vectors_only, t);
  CHECK(kkt_residual(qp, t) < 1e-11);
  CHECK(rel_diff(t, s) == 0.0);  // the same operations on the same numbers
}
