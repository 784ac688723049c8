// build_target(): which build of core/stageqp the dynamic loader took. The x86-64-v3 build lives
// in glibc-hwcaps/x86-64-v3/ beside the portable one (core/stageqp/CMakeLists.txt); the loader
// takes it on a CPU of that level unless GLIBC_TUNABLES masks AVX2, as the test
// test_stageqp_portable does (the whole of test_stageqp against the portable build).
#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>

#include "belay/stageqp/stage_qp.hpp"

TEST_CASE("build_target names the build of core/stageqp that the loader took", "[stageqp]") {
  const std::string got = belay::stageqp::build_target();
  std::string expect = BELAY_TEST_STAGEQP_BUILD;  // the main build's
#if defined(BELAY_TEST_STAGEQP_HWCAPS) && defined(__x86_64__)
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const bool masked = tunables && std::string(tunables).find("-AVX2") != std::string::npos;
  if (__builtin_cpu_supports("x86-64-v3") && !masked) expect = "x86-64-v3";
#endif
  CHECK(got == expect);
}
