// RiccatiSolver::factor() and solve(), and kkt_residual_rhs() (every refinement step), do not
// allocate once the solver is built: global operator new, and malloc itself (Eigen allocates
// with malloc, not new), are replaced by counting ones.
#include <cstdlib>
#include <new>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "belay/stageqp/riccati.hpp"
#include "random_qp.hpp"

// GCC sees new's malloc and delete's free inlined into the same caller and warns of a mismatch
// that the replacement makes consistent.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif

namespace {
bool counting = false;
long allocations = 0;
void note() {
  if (counting) ++allocations;
}
}  // namespace

void* operator new(std::size_t n) {
  note();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void* operator new(std::size_t n, std::align_val_t a) {
  note();
  if (void* p =
          std::aligned_alloc(static_cast<std::size_t>(a), (n + static_cast<std::size_t>(a) - 1) &
                                                              ~(static_cast<std::size_t>(a) - 1)))
    return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return operator new(n, a);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

// malloc's family, forwarded to glibc's own. Not under a sanitizer, which owns malloc: there only
// operator new is counted.
#if defined(__SANITIZE_ADDRESS__)
#define STAGEQP_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define STAGEQP_COUNT_MALLOC 0
#endif
#endif
#ifndef STAGEQP_COUNT_MALLOC
#define STAGEQP_COUNT_MALLOC 1
#endif
#if STAGEQP_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t s) {
  note();
  return __libc_calloc(n, s);
}
void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t a, std::size_t n) {
  note();
  return __libc_memalign(a, n);
}
void* memalign(std::size_t a, std::size_t n) {
  note();
  return __libc_memalign(a, n);
}
int posix_memalign(void** p, std::size_t a, std::size_t n) {
  note();
  *p = __libc_memalign(a, n);
  return *p ? 0 : 12;  // ENOMEM
}
}
#endif

using namespace belay::stageqp;
using stageqp_test::random_qp;
using stageqp_test::uniform_dims;

namespace {
// Allocations made by f().
template <class F>
long count(F&& f) {
  allocations = 0;
  counting = true;
  f();
  counting = false;
  return allocations;
}
}  // namespace

TEST_CASE("the allocation counter sees new and malloc", "[stageqp][alloc]") {
  CHECK(count([] { std::vector<double> v(100); }) >= 1);
  CHECK(count([] { Eigen::MatrixXd m(20, 20); }) >= 1);
#if STAGEQP_COUNT_MALLOC
  CHECK(count([] { std::free(std::malloc(64)); }) == 1);
#endif
}

TEST_CASE("RiccatiSolver::factor and solve do not allocate", "[stageqp][alloc]") {
  // Every path: rows in u, state rows pushed back, a fixed initial state, p, varying sizes.
  auto dims = uniform_dims(12, 6, 3, 1, 2);
  dims[0].ng = 6;
  dims[5].ng = 4;
  dims[7].nx = 8;
  StageQp qp = random_qp(dims, 1, 5);
  qp[0].G.setZero();
  qp[0].G.leftCols(6).setIdentity();
  qp[5].G.middleCols(6, 3).setZero();  // stage 5: four state rows
  // The counter sees the library's own allocations (Eigen's mallocs inside libbelay_stageqp).
  CHECK(count([&] { RiccatiSolver probe(qp); }) > 100);  // about 20 Eigen buffers a stage
  // The last stage's two rows as a border (the default) and pushed back.
  const bool border = GENERATE(true, false);
  RiccatiOptions options;
  options.border_last_rows = border;
  RiccatiSolver solver(qp, options);
  QpSolution s = make_solution(qp);
  REQUIRE(solver.factor(qp).inertia == Inertia::correct);
  REQUIRE(solver.pushed_rows(5) == 4);
  REQUIRE(solver.bordered_rows() == (border ? 2 : 0));
  solver.solve(qp, s);  // the first call may touch lazily built state (none expected)
  const double r0 = kkt_residual(qp, s);
  CHECK(r0 < 1e-8);
  FactorInfo info;
  const long n = count([&] {
    for (int rep = 0; rep < 3; ++rep) {
      info = solver.factor(qp);
      solver.solve(qp, s);
      qp[3].h(0) += 1.0;  // a second right-hand side
      solver.solve(qp, s);
    }
  });
  CHECK(info.inertia == Inertia::correct);
  CHECK(n == 0);
  CHECK(kkt_residual(qp, s) < 1e-8);
  // The refinement's residual as a right-hand side, into a QP of the same shape; its buffer
  // grows on the first call of a thread only.
  StageQp rq = qp;
  kkt_residual_rhs(qp, s, rq);
  const long nr = count([&] {
    for (int rep = 0; rep < 3; ++rep) kkt_residual_rhs(qp, s, rq);
  });
  CHECK(nr == 0);
}
