// bench_stageqp — time per call of RiccatiSolver::factor() and solve() on stage QPs shaped like
// belay's benchmark problems, with the dense solver beside it where that is small enough.
//
// Shapes:
// Random data, seeded: H positive definite, A = I + a small skew part.
//   jump   K = 100, nx = 33, nu = 27, 12 hard rows a stage of which 3 are state rows (no rank
//          in u, pushed back; not at stage 0), the initial state fixed, 3 rows on x_K; np = 0.
//          ng = 21: the jump's own row counts, 18 rows with rank in u (most controls fixed).
//   chain  B4's hanging chain with n masses: nx = 6n + 3, nu = 3, K = 100 (the yaml's
//          intervals), the initial state fixed and 3 terminal rows (the end mass); n = 1..32.
//   cart   B1's cart-pole: nx = 4, nu = 1, K = N = 25..3200, initial and final state fixed.
// Deterministic:
//   cart-dt  the cart-pole's structure with its time step dt = 3 / N (make_cart_dt).
// Mflop/s counts the recursion's main dense operations (a model of the flops, not a hardware
// counter): see factor_flops() / solve_flops().
//
// Times are the thread's CPU time (clock_gettime(CLOCK_THREAD_CPUTIME_ID)).
//
// Usage: bench_stageqp [--quick] [--no-dense] [--only jump|chain|cart|cart-dt]   (measures only)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "belay/stageqp/dense.hpp"
#include "belay/stageqp/riccati.hpp"
#include "belay/stageqp/stage_threads.hpp"
#include "cart_dt.hpp"
#include "small_gemm.hpp"

namespace {

using namespace belay::stageqp;
using belay::stageqp::bench::make_cart_dt;

Eigen::MatrixXd randn(std::mt19937& rng, int r, int c) {
  std::normal_distribution<double> n01;
  Eigen::MatrixXd m(r, c);
  for (int j = 0; j < c; ++j)
    for (int i = 0; i < r; ++i) m(i, j) = n01(rng);
  return m;
}

// dims: the stages; fixed_x0: unit rows on x_0 (stage 0's first nx rows); state_rows[k]: how
// many of stage k's rows (the first ones after the x_0 rows) involve only x_k.
StageQp make_qp(const std::vector<StageDims>& dims, int np, bool fixed_x0,
                const std::vector<int>& state_rows, unsigned seed) {
  std::mt19937 rng(seed);
  StageQp qp(dims, np);
  for (int k = 0; k < qp.n_stages(); ++k) {
    QpStage& s = qp[k];
    const StageDims& d = qp.dims(k);
    const int nw = d.nx + d.nu + np;
    const Eigen::MatrixXd M = randn(rng, nw, nw);
    s.H = M * M.transpose() / nw + Eigen::MatrixXd::Identity(nw, nw);
    s.h = randn(rng, nw, 1);
    if (s.A.rows() > 0) {
      // Near-orthogonal (I + a small skew part): a discretized mechanical system neither blows up
      // nor damps out over 100 stages (a random I + 0.05 N(0,1) grows like 2^K for nx = 195).
      const Eigen::MatrixXd W = randn(rng, s.A.rows(), d.nx);
      s.A = Eigen::MatrixXd::Identity(s.A.rows(), d.nx);
      if (s.A.rows() == d.nx) s.A += 0.1 * (W - W.transpose()) / std::sqrt(2.0 * d.nx);
      s.B = 0.1 * randn(rng, s.B.rows(), d.nu);
      s.P = 0.1 * randn(rng, s.P.rows(), np);
      s.b = randn(rng, s.b.rows(), 1);
    }
    s.G = randn(rng, d.ng, nw);
    s.g = randn(rng, d.ng, 1);
    int first = 0;
    if (k == 0 && fixed_x0) {
      s.G.topRows(d.nx).setZero();
      s.G.topLeftCorner(d.nx, d.nx).setIdentity();
      first = d.nx;
    }
    const int ns = state_rows[static_cast<std::size_t>(k)];
    s.G.block(first, d.nx, ns, d.nu + np).setZero();
  }
  return qp;
}

double sweep_flops(const StageQp& qp, const RiccatiSolver& r);

// The flop model of the code in riccati.cpp, given the ranks it found (a bordered last stage
// takes no part in the recursion; its border costs a sweep per row).
double factor_flops(const StageQp& qp, const RiccatiSolver& r) {
  double f = r.bordered_rows() * sweep_flops(qp, r);
  const int K = qp.n_stages() - 1;
  for (int k = 0; k <= K; ++k) {
    const double n = qp.dims(k).nx + qp.np(), m = qp.dims(k).nu;
    const double n1 = k < K ? qp.dims(k + 1).nx + qp.np() : 0;
    const double g1 = k < K ? r.pushed_rows(k + 1) : 0;
    const double ng = k == K && r.bordered_rows() > 0 ? 0 : qp.dims(k).ng;
    const double rows = ng + g1, rho = r.control_rank(k), nz = m - rho;
    // P [B~ A~], then R, S and Q (a whole product since 2026-12-24)
    f += 2 * n1 * n1 * (n + m) + 2 * m * n1 * (m + n) + 2 * n * n1 * n;
    f += 2 * g1 * n1 * (m + n);     // pushed rows
    f += 2 * rows * (m + n) * rho;  // LU
    if (rho > 0)
      f += rho * rho * (nz + n) + 2 * m * m * nz + 2 * nz * m * nz + 2 * m * m * n +
           2 * nz * m * n + 2 * m * nz * n + 2 * n * m * n;  // P's Y terms: one product
    f += nz * nz * nz / 3 + 2 * nz * nz * n + nz * n * n;    // Cholesky, C^-1 T, C^-T, T'T
    if (rho == 0) f += 2 * m * nz * n;
  }
  return f;
}

// One backward and forward pass.
double sweep_flops(const StageQp& qp, const RiccatiSolver& r) {
  double f = 0;
  const int K = qp.n_stages() - 1;
  for (int k = 0; k <= K; ++k) {
    const double n = qp.dims(k).nx + qp.np(), m = qp.dims(k).nu;
    const double n1 = k < K ? qp.dims(k + 1).nx + qp.np() : 0;
    const double g1 = k < K ? r.pushed_rows(k + 1) : 0;
    const double ng = k == K && r.bordered_rows() > 0 ? 0 : qp.dims(k).ng;
    const double rows = ng + g1, rho = r.control_rank(k), nz = m - rho;
    // backward: P b, B'v, A'v, the pushed rows, LU apply, U1, R y, Z'w, C, Z tmp, p
    f += 2 * n1 * n1 + 2 * m * n1 + 2 * n * n1 + 2 * g1 * n1 + 2 * rows * rho + rho * rho;
    f += 2 * m * m + 4 * nz * m + 2 * nz * nz + 4 * n * m + 2 * nz * n;
    // forward: K x, R u + S x, U1', L', x_{k+1}, lambda
    f += 2 * m * n + 2 * m * m + 2 * m * n + rho * rho + 2 * rows * rho + 2 * n1 * (n + m);
    f += 2 * n1 * n1 + 2 * g1 * n1;
  }
  return f;
}

// A solve: one sweep, or with a border two and the border's own solve.
double solve_flops(const StageQp& qp, const RiccatiSolver& r) {
  const double b = r.bordered_rows();
  const double nw = qp.dims(qp.n_stages() - 1).nx + qp.np();
  return (b > 0 ? 2 : 1) * sweep_flops(qp, r) + 2 * b * b + 4 * b * nw;
}

// Seconds on `clock`: CLOCK_THREAD_CPUTIME_ID counts this thread's CPU time only (on a shared
// machine, wall time counts the other processes' turns); CLOCK_MONOTONIC is the wall clock, for
// loops that run on several threads.
double seconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Seconds per call of f on `clock`, over repeats filling about `budget` seconds (at least 3).
template <class F>
double per_call(F&& f, double budget, clockid_t clock) {
  int reps = 0;
  const double t0 = seconds(clock);
  double el = 0;
  do {
    f();
    ++reps;
    el = seconds(clock) - t0;
  } while (el < budget || reps < 3);
  return el / reps;
}

// CPU seconds per call (after one call to warm up).
template <class F>
double time_per_call(F&& f, double budget) {
  f();
  return per_call(f, budget, CLOCK_THREAD_CPUTIME_ID);
}

// Wall seconds per call, the fastest of 5 rounds.
template <class F>
double wall_per_call(F&& f, double budget) {
  f();
  double best = 1e300;
  for (int round = 0; round < 5; ++round)
    best = std::min(best, per_call(f, budget / 5, CLOCK_MONOTONIC));
  return best;
}

struct Row {
  std::string name;
  std::function<StageQp()> make;  // built only when run (the large shapes take memory)
  bool dense;
};

void run(const Row& row, double budget) {
  StageQp qp = row.make();
  RiccatiSolver r(qp);
  QpSolution s = make_solution(qp);
  const FactorInfo info = r.factor(qp);
  if (info.inertia != Inertia::correct) {
    std::printf("| %s | factor failed: %.*s |\n", row.name.c_str(),
                static_cast<int>(info.notes.size()), info.notes.data());
    return;
  }
  const double tf = time_per_call([&] { r.factor(qp); }, budget);
  const double ts = time_per_call([&] { r.solve(qp, s); }, budget);
  // A product with the KKT matrix (a GMRES refinement step's other half).
  StageQp out(qp.all_dims(), qp.np());
  const double tp = time_per_call([&] { kkt_product(qp, s, out); }, budget);
  // The same by the wall clock, on one thread and on two (StageThreads).
  const double tp1 = wall_per_call([&] { kkt_product(qp, s, out); }, budget);
  StageThreads two(2);
  const double tp2 = wall_per_call([&] { kkt_product(qp, s, out, &two); }, budget);
  // The residual (refinement's test); the backward error's denominators for a solution, with
  // the matrix's |K| 1 known (GmresRefiner::refine computes them once per solve, |K| 1 once per
  // matrix), and the error of a residual against them (once per restart cycle).
  const double tr = time_per_call([&] { kkt_residual_rhs(qp, s, out); }, budget);
  BackwardErrorWork bw(qp);
  kkt_residual_backward(qp, s, out, bw);
  const double tsc = time_per_call([&] { backward_error_scale(qp, s, bw, true); }, budget);
  double sink = 0;
  const double te = time_per_call([&] { sink += backward_error(out, bw); }, budget);
  if (!(sink >= 0)) std::printf("(backward error not finite)\n");
  // The KKT residual relative to the solution's size.
  double scale = 1.0;
  for (const auto* v : {&s.x, &s.u, &s.lambda, &s.nu})
    for (const auto& e : *v)
      if (e.size() > 0) scale = std::max(scale, e.lpNorm<Eigen::Infinity>());
  const double res = kkt_residual(qp, s) / scale;
  // The same with the last stage's rows pushed back through the dynamics (no border).
  std::string pushed = "-";
  if (r.bordered_rows() > 0) {
    RiccatiSolver rp(qp, RiccatiOptions{.border_last_rows = false});
    QpSolution sp = make_solution(qp);
    if (rp.factor(qp).inertia == Inertia::correct) {
      rp.solve(qp, sp);
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.1e", kkt_residual(qp, sp) / scale);
      pushed = buf;
    }
  }
  const double ff = factor_flops(qp, r), fs = solve_flops(qp, r);
  std::string dense = "-";
  if (row.dense) {
    DenseKktSolver d(qp);
    QpSolution sd = make_solution(qp);
    const double td = time_per_call(
        [&] {
          d.factor(qp);
          d.solve(qp, sd);
        },
        budget);
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3g", td * 1e3);
    dense = buf;
  }
  std::printf(
      "| %s | %d | %d | %.4g | %.0f | %.4g | %.0f | %.4g | %.4g / %.4g | %.4g | %.4g | %.3g | %.1e "
      "| %s | %s |\n",
      row.name.c_str(), qp.n_var(), qp.n_row(), tf * 1e3, ff / tf * 1e-6, ts * 1e3, fs / ts * 1e-6,
      tp * 1e3, tp1 * 1e3, tp2 * 1e3, tr * 1e3, tsc * 1e3, te * 1e3, res, pushed.c_str(),
      dense.c_str());
}

std::vector<StageDims> uniform(int K, int nx, int nu, int ng, int ng_last) {
  std::vector<StageDims> d(static_cast<std::size_t>(K) + 1, StageDims{nx, nu, ng});
  d.back() = StageDims{nx, 0, ng_last};
  return d;
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, dense = true;
  std::string only;  // run only the shapes whose name starts with this
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0)
      quick = true;
    else if (std::strcmp(argv[i], "--no-dense") == 0)
      dense = false;
    else if (std::strcmp(argv[i], "--only") == 0 && i + 1 < argc)
      only = argv[++i];
    else {
      std::fprintf(
          stderr, "usage: bench_stageqp [--quick] [--no-dense] [--only jump|chain|cart|cart-dt]\n");
      return 2;
    }
  }
  const double budget = quick ? 0.02 : 0.3;
  std::vector<Row> rows;
  {
    // Jump: 12 rows a stage, 3 of them state rows; x_0 fixed (33 more rows at stage 0).
    const int K = 100, nx = 33, nu = 27;
    auto d = uniform(K, nx, nu, 12, 3);
    d[0].ng = nx + 12;
    std::vector<int> srows(static_cast<std::size_t>(K) + 1, 3);
    srows[0] = 0;  // x_0 is fixed: stage 0's own 12 rows all have rank in u_0
    rows.push_back(
        {"jump K=100 nx=33 nu=27 ng=12", [=] { return make_qp(d, 0, true, srows, 1); }, false});
  }
  {
    // The jump's row counts: 18 rows with rank in u (most of the 27 controls fixed, as the
    // stance and flight rows fix the forces) and 3 state rows (the anchor) a stage.
    const int K = 100, nx = 33, nu = 27;
    auto d = uniform(K, nx, nu, 21, 3);
    d[0].ng = nx + 21;
    std::vector<int> srows(static_cast<std::size_t>(K) + 1, 3);
    srows[0] = 0;
    rows.push_back(
        {"jump K=100 nx=33 nu=27 ng=21", [=] { return make_qp(d, 0, true, srows, 4); }, false});
  }
  for (int n : {1, 2, 4, 8, 16, 32}) {
    if (quick && n > 8) break;
    const int K = 100, nx = 6 * n + 3;
    auto d = uniform(K, nx, 3, 0, 3);
    d[0].ng = nx;
    std::vector<int> srows(static_cast<std::size_t>(K) + 1, 0);
    srows.back() = 3;
    rows.push_back({"chain n=" + std::to_string(n) + " nx=" + std::to_string(nx),
                    [=] { return make_qp(d, 0, true, srows, 2); }, false});
  }
  for (int N = 25; N <= 3200; N *= 2) {
    if (quick && N > 400) break;
    auto d = uniform(N, 4, 1, 0, 4);
    d[0].ng = 4;
    std::vector<int> srows(static_cast<std::size_t>(N) + 1, 0);
    srows.back() = 4;
    rows.push_back(
        {"cart N=" + std::to_string(N), [=] { return make_qp(d, 0, true, srows, 3); }, N <= 50});
  }
  for (int N = 25; N <= 3200; N *= 2) {
    if (quick && N > 400) break;
    rows.push_back({"cart-dt N=" + std::to_string(N), [=] { return make_cart_dt(N, 4); }, N <= 50});
  }
  // Which products the recursion uses (core/stageqp/src/small_gemm.hpp).
  std::printf("products: %s\n\n",
              belay::stageqp::detail::gemm_uses_libxsmm()
                  ? "kernels from libxsmm's generator (BELAY_SMALL_GEMM=eigen: Eigen's)"
                  : "Eigen's");
  std::printf(
      "| shape | n | m | factor ms | factor Mflop/s | solve ms | solve Mflop/s | K s ms | "
      "K s wall ms, 1 / 2 threads | residual ms | backward error scale ms | backward error ms | "
      "rel. residual | rel. residual, last rows pushed back | dense factor+solve ms |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (Row& row : rows) {
    if (!only.empty() && row.name.rfind(only, 0) != 0) continue;
    row.dense = row.dense && dense;
    run(row, budget);
  }
  return 0;
}
