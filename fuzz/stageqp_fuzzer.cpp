// libFuzzer harness: stage QPs of every shape and degeneracy through stageqp's two KKT solvers.
// The bytes choose the stages' sizes (up to 5 stages of 1 to 4 states, up to 3 controls, 5 rows,
// and up to 2 global parameters), the solvers' options (and whether factor() is told to expect the
// wrong inertia), and every entry from a small alphabet that makes zero blocks, dependent rows,
// tiny and huge pivots, and NaN or infinity likely.
//
// What must hold (riccati.hpp and stage_qp.hpp): a shape StageQp refuses is refused with
// std::invalid_argument; factor() returns a FactorInfo for any data; solve() after a factor() that
// was not `correct` throws std::logic_error; after a `correct` one it fills a solution with the
// same bits when called again, finite when every entry is of moderate size (|v| <= 7, or 0); the
// KKT residual and its backward error of that solution have the same bits on two threads
// (StageThreads) as on one. Anything else (a crash, a sanitizer report, another exception) is a
// finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "belay/stageqp/dense.hpp"
#include "belay/stageqp/riccati.hpp"
#include "belay/stageqp/stage_threads.hpp"

namespace {

using namespace belay::stageqp;

struct Bytes {
  const std::uint8_t* p;
  std::size_t n, i = 0;
  int next() { return i < n ? p[i++] : 0; }
  int below(int m) { return next() % m; }
};

// The alphabet of entries: mostly small integers and zeros (moderate: the first 16), then scales
// and non-finite values.
double entry(Bytes& in, bool& moderate) {
  static const double alphabet[] = {0,    0,   0,     1,    -1,    2,      -2,   0.5,
                                    -0.5, 3,   0.1,   -0.1, 7,     -7,     0.25, -3,
                                    1e-8, 1e8, -1e-8, 1e15, 1e-15, 1e-300, NAN,  INFINITY};
  constexpr int n = sizeof alphabet / sizeof alphabet[0];
  const int i = in.below(n);
  moderate = moderate && i < 16;
  return alphabet[i];
}

template <class M>
void fill(M& m, Bytes& in, bool& moderate) {
  for (Eigen::Index j = 0; j < m.cols(); ++j)
    for (Eigen::Index i = 0; i < m.rows(); ++i) m(i, j) = entry(in, moderate);
}

bool solution_finite(const QpSolution& s) {
  auto ok = [](const std::vector<Eigen::VectorXd>& v) {
    for (const auto& x : v)
      if (!x.allFinite()) return false;
    return true;
  };
  return ok(s.x) && ok(s.u) && ok(s.lambda) && ok(s.nu) && s.p.allFinite();
}

bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(),
                                       sizeof(double) * static_cast<std::size_t>(a.size())) == 0);
}
bool same_bits(const StageQp& a, const StageQp& b) {
  for (int k = 0; k < a.n_stages(); ++k)
    if (!same_bits(a[k].h, b[k].h) || !same_bits(a[k].b, b[k].b) || !same_bits(a[k].g, b[k].g))
      return false;
  return true;
}

// The residual of s and its backward error, serially and on two threads: the same bits.
void check_threads(const StageQp& qp, const QpSolution& s) {
  static StageThreads threads(2);
  StageQp one(qp.all_dims(), qp.np()), two(qp.all_dims(), qp.np());
  kkt_residual_rhs(qp, s, one);
  kkt_residual_rhs(qp, s, two, &threads);
  if (!same_bits(one, two)) std::abort();
  BackwardErrorWork w1(qp), w2(qp);
  const double e1 = kkt_residual_backward(qp, s, one, w1);
  const double e2 = kkt_residual_backward(qp, s, two, w2, false, &threads);
  if (std::memcmp(&e1, &e2, sizeof e1) != 0 || !same_bits(one, two) ||
      !same_bits(w1.scale, w2.scale))
    std::abort();
}

bool same_bits(const QpSolution& a, const QpSolution& b) {
  auto eq = [](const std::vector<Eigen::VectorXd>& x, const std::vector<Eigen::VectorXd>& y) {
    for (std::size_t k = 0; k < x.size(); ++k)
      if (!same_bits(x[k], y[k])) return false;
    return true;
  };
  return same_bits(a.p, b.p) && eq(a.x, b.x) && eq(a.u, b.u) && eq(a.lambda, b.lambda) &&
         eq(a.nu, b.nu);
}

// One solver through the contract.
// With `hint`, factor() is told to expect the wrong inertia (the riccati solver then orders its
// recursions differently).
void exercise(KktSolver& solver, const StageQp& qp, bool moderate, bool hint) {
  if (hint) solver.expect_wrong_inertia();
  const FactorInfo info = solver.factor(qp);
  QpSolution s = make_solution(qp);
  if (info.inertia != Inertia::correct) {
    try {
      solver.solve(qp, s);
    } catch (const std::logic_error&) {
      return;  // as documented
    }
    std::abort();  // solve() accepted a failed factorization
  }
  solver.solve(qp, s);
  QpSolution again = make_solution(qp);
  solver.solve(qp, again);
  if (!same_bits(s, again)) std::abort();
  if (moderate && !solution_finite(s)) std::abort();
  check_threads(qp, s);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in{data, size};
  const int stages = 1 + in.below(5), np = in.below(3);
  std::vector<StageDims> dims(static_cast<std::size_t>(stages));
  // At least one state per stage: in a stage without states Eigen forms blocks of empty
  // matrices by offsetting their null data pointer, which clang's UBSan reports (GCC's does not;
  // tests/stageqp solves such shapes against the dense solver).
  for (auto& d : dims) d = {1 + in.below(4), in.below(4), in.below(6)};
  if (in.below(4) == 0) dims.back().nu = in.below(2);  // also the shapes StageQp refuses
  StageQp qp;
  try {
    qp = StageQp(dims, np);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  bool moderate = true;  // every entry of moderate size: then a solution must be finite
  for (int k = 0; k < qp.n_stages(); ++k) {
    QpStage& s = qp[k];
    fill(s.H, in, moderate);
    s.H = (0.5 * (s.H + s.H.transpose())).eval();  // the solvers read a symmetric H
    for (auto* m : {&s.A, &s.B, &s.P, &s.G}) fill(*m, in, moderate);
    for (auto* v : {&s.h, &s.b, &s.g}) fill(*v, in, moderate);
    // Some stages' first rows without a control part (state rows: pushed back, or a border).
    const StageDims& d = qp.dims(k);
    if (d.ng > 0 && d.nu > 0 && in.below(3) == 0)
      s.G.block(0, d.nx, (d.ng + 1) / 2, d.nu).setZero();
  }
  RiccatiOptions ro;
  const double tolerances[] = {1e-8, 0.0, 1e-4, 1e-14};
  ro.rank_tol = tolerances[in.below(4)];
  ro.pivot_tol = tolerances[in.below(4)];
  ro.border_last_rows = in.below(2) == 0;
  const double weak[] = {0.0, 0.5, 1.0};
  ro.weak_row_tol = weak[in.below(3)];
  const double thresholds[] = {0.1, 1.0, 1e-6};  // the default, by magnitude, the loosest
  ro.lu_pivot_threshold = thresholds[in.below(3)];
  const bool hint = in.below(2) == 0;
  RiccatiSolver riccati(qp, ro);
  exercise(riccati, qp, moderate, hint);
  for (int k = 0; k < qp.n_stages(); ++k)
    if (riccati.control_rank(k) < 0 || riccati.pushed_rows(k) < 0) std::abort();
  DenseKktSolver dense(qp);
  exercise(dense, qp, moderate, hint);
  return 0;
}
