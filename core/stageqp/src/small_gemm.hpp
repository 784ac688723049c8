// small_gemm: C = A B or C += A B for the recursion's small dense blocks (a few dozen rows and
// columns), column-major with unit inner stride.
//
// Eigen packs both operands on every call, which at the jump's sizes (33 x 33 x 33) costs about
// as much as the multiply-adds. A kernel generated for the shape and the running CPU by
// libxsmm's code generator does not pack and runs 1.5-2x faster there (docs/performance.md).
// With BELAY_HAVE_LIBXSMM, an x86-64 CPU with AVX2 or AVX-512 and every size at most kMaxDim the
// product goes to such a kernel, generated on the shape's first use and kept; otherwise to
// Eigen (also with BELAY_SMALL_GEMM=eigen in the environment). The operands must not alias C.
#pragma once

#include <Eigen/Core>
#include <cassert>

namespace belay::stageqp::detail {

// Sizes above this go to Eigen. (The generated kernels were still 1.4x faster than Eigen at
// 195 x 195 x 195, B4 with 32 masses, measured with hot caches.)
inline constexpr int kMaxDim = 256;

// C (m x n, leading dimension ldc) = A (m x k, lda) B (k x n, ldb), plus C if accumulate.
void gemm(int m, int n, int k, const double* a, int lda, const double* b, int ldb, double* c,
          int ldc, bool accumulate);

// Whether products go to generated kernels at all (the build, the CPU, the environment).
bool gemm_uses_libxsmm();

// The same on Eigen blocks (column-major, unit inner stride: checked at compile time).
template <class C, class A, class B>
void gemm(C&& c, const A& a, const B& b, bool accumulate) {
  using CT = std::decay_t<C>;
  static_assert(!CT::IsRowMajor && !A::IsRowMajor && !B::IsRowMajor,
                "small_gemm: column-major blocks only");
  static_assert(CT::InnerStrideAtCompileTime == 1 && A::InnerStrideAtCompileTime == 1 &&
                    B::InnerStrideAtCompileTime == 1,
                "small_gemm: unit inner stride only");
  assert(a.rows() == c.rows() && b.cols() == c.cols() && a.cols() == b.rows());
  gemm(static_cast<int>(c.rows()), static_cast<int>(c.cols()), static_cast<int>(a.cols()), a.data(),
       static_cast<int>(a.outerStride()), b.data(), static_cast<int>(b.outerStride()), c.data(),
       static_cast<int>(c.outerStride()), accumulate);
}

}  // namespace belay::stageqp::detail
