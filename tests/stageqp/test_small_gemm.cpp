// small_gemm (core/stageqp/src/small_gemm.hpp): the recursion's products, through kernels that
// libxsmm's generator makes where the build has it, against Eigen's on the same blocks.
#include <catch2/catch.hpp>

#include <array>
#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "small_gemm.hpp"

using Eigen::MatrixXd;
namespace sd = belay::stageqp::detail;

TEST_CASE("small_gemm: C = A B and C += A B on blocks as Eigen computes them", "[stageqp]") {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> dim(0, 40);
  // Sizes from empty to beyond kMaxDim (Eigen's path), on blocks with leading dimensions larger
  // than their rows (the recursion's scratch is sized to the largest stage).
  std::vector<std::array<int, 3>> shapes = {{0, 5, 3},    {4, 0, 3},    {4, 5, 0},
                                            {1, 1, 1},    {33, 33, 33}, {27, 60, 33},
                                            {99, 99, 99}, {260, 3, 257}};
  for (int t = 0; t < 40; ++t) shapes.push_back({dim(rng), dim(rng), dim(rng)});
  for (const auto& [m, n, k] : shapes) {
    for (const bool acc : {false, true}) {
      INFO("m " << m << " n " << n << " k " << k << (acc ? " accumulate" : ""));
      const MatrixXd Abig = MatrixXd::Random(m + 3, k + 2), Bbig = MatrixXd::Random(k + 1, n + 4);
      MatrixXd Cbig = MatrixXd::Random(m + 2, n + 1);
      // NaN where C is not read: with accumulate false its old values must not matter.
      if (!acc) Cbig.block(2, 1, m, n).setConstant(std::numeric_limits<double>::quiet_NaN());
      MatrixXd expect = Cbig;
      const auto A = Abig.block(1, 2, m, k);
      const auto B = Bbig.block(1, 0, k, n);
      if (acc)
        expect.block(2, 1, m, n).noalias() += A * B;
      else
        expect.block(2, 1, m, n).noalias() = A * B;
      sd::gemm(Cbig.block(2, 1, m, n), A, B, acc);
      // Different kernels sum in different orders: agreement to rounding, and nothing outside
      // the block touched.
      const double scale = 1 + std::max(expect.cwiseAbs().maxCoeff(), 1.0) * (k + 1);
      CHECK((Cbig - expect).cwiseAbs().maxCoeff() <= 1e-14 * scale);
      CHECK(Cbig.allFinite());
    }
  }
}

TEST_CASE("small_gemm: says whether generated kernels serve the products", "[stageqp]") {
  // They do where the build has libxsmm's generator, the CPU has AVX2 (x86-64) and
  // BELAY_SMALL_GEMM=eigen does not turn them off.
  bool expect = false;
#if defined(BELAY_TEST_EXPECT_LIBXSMM) && defined(__x86_64__)
  const char* e = std::getenv("BELAY_SMALL_GEMM");
  expect = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
           !(e && std::string(e) == "eigen");
#endif
  CHECK(sd::gemm_uses_libxsmm() == expect);
}
