// Native code: Function::generate_c and Function::jit give the interpreter's numbers.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "belay/sym/function.hpp"
#include "fd.hpp"
#include "random_expr.hpp"

using belay::sym::Expr;
using belay::sym::Function;
using belay::sym::VectorX;
using namespace symtest;

namespace {

// One Function holding random trees rooted at every kind of operation, so that
// one compilation covers the code generated for each of them.
Function all_ops_function() {
  VectorX x = belay::sym::symbols("x", 4);
  std::vector<Expr> xv(x.data(), x.data() + x.size());
  std::vector<Expr> outs;
  for (int ki = 0; ki < kNumKinds; ++ki)
    for (unsigned s = 0; s < 3; ++s) {
      std::mt19937 rng(7000u + 10u * static_cast<unsigned>(ki) + s);
      RandomTree<Expr> gen(rng, xv);
      outs.push_back(gen.make(3, static_cast<Kind>(ki)));
    }
  VectorX y(static_cast<Eigen::Index>(outs.size()));
  for (std::size_t i = 0; i < outs.size(); ++i) y(static_cast<Eigen::Index>(i)) = outs[i];
  return Function("all_ops", {{"x", x}}, {{"y", y}, {"s", y.sum()}});
}

struct TempDir {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("belay-test-sym-jit-" + std::to_string(::getpid()));
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

bool same_bits(const std::vector<std::vector<double>>& a,
               const std::vector<std::vector<double>>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].size() != b[i].size()) return false;
    if (!a[i].empty() && std::memcmp(a[i].data(), b[i].data(), a[i].size() * sizeof(double)) != 0)
      return false;
  }
  return true;
}

}  // namespace

TEST_CASE("generate_c names the symbol and every port", "[jit]") {
  const Function f = all_ops_function();
  const std::string c = f.generate_c("belay_test_all_ops");
  CHECK_THAT(c, Catch::Contains("belay_test_all_ops"));
  CHECK_THAT(c, Catch::Contains("const double* const* in"));
  CHECK(c.size() > 1000);
  CHECK_FALSE(f.is_native());
}

TEST_CASE("jit: native code gives the interpreter's bits for every operation", "[jit]") {
  TempDir dir;
  Function::JitOptions opt;
  opt.cache_dir = dir.path.string();
  const Function f = all_ops_function();
  const Function j = f.jacobian(0, 0);
  const Function fn = f.jit(opt);
  const Function jn = j.jit(opt);
  CHECK(fn.is_native());
  CHECK(jn.is_native());
  CHECK(fn.name() == f.name());
  CHECK(fn.n_in() == f.n_in());
  CHECK(fn.sparsity_out(0) == f.sparsity_out(0));
  CHECK(jn.sparsity_out(0) == j.sparsity_out(0));
  std::mt19937 rng(3);
  for (int t = 0; t < 20; ++t) {
    const Vec x = random_vec(rng, 4);
    INFO("point " << t);
    CHECK(same_bits(fn({x}), f({x})));
    CHECK(same_bits(jn({x}), j({x})));
  }
  // Null input reads zeros, null output is skipped, as in the interpreter.
  const Vec x = random_vec(rng, 4);
  std::vector<double> y(static_cast<std::size_t>(fn.nnz_out(0))), y2(y.size());
  auto w = fn.workspace();
  const double* in[1] = {nullptr};
  double* out[2] = {y.data(), nullptr};
  fn.eval(in, out, w.work.data());
  auto wi = f.workspace();
  double* out2[2] = {y2.data(), nullptr};
  f.eval(in, out2, wi.work.data());
  CHECK(std::memcmp(y.data(), y2.data(), y.size() * sizeof(double)) == 0);
  // Checked evaluation still validates sizes.
  REQUIRE_THROWS_WITH(fn({{1.0, 2.0}}), Catch::Contains("all_ops"));
  // A second jit of the same program comes from the cache and agrees too.
  const Function again = f.jit(opt);
  CHECK(same_bits(again({x}), f({x})));
}

TEST_CASE("jit: a compiler that fails is reported, not a crash", "[jit]") {
  TempDir dir;
  Function::JitOptions opt;
  opt.cache_dir = dir.path.string();
  opt.compiler = "/nonexistent/belay-no-such-cc";
  Expr a = Expr::symbol("a");
  const Function f("jit_fail", {{"a", a}}, {{"o", sin(a)}});
  CHECK_THROWS_AS(f.jit(opt), std::runtime_error);
}

TEST_CASE("jit: threads of one process compiling the same program into one cache", "[jit]") {
  // They build under distinct temporary names, so none removes another's source or object.
  TempDir dir;
  Function::JitOptions opt;
  opt.cache_dir = dir.path.string();
  const Function f = all_ops_function();
  std::vector<Function> native(4);
  std::vector<std::string> errors(native.size());
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < native.size(); ++i)
    threads.emplace_back([&, i] {
      try {
        native[i] = f.jit(opt);
      } catch (const std::exception& e) {
        errors[i] = e.what();
      }
    });
  for (std::thread& t : threads) t.join();
  std::mt19937 rng(11);
  const Vec x = random_vec(rng, 4);
  for (std::size_t i = 0; i < native.size(); ++i) {
    INFO("thread " << i << ": " << errors[i]);
    REQUIRE(errors[i].empty());
    CHECK(native[i].is_native());
    CHECK(same_bits(native[i]({x}), f({x})));
  }
  // One object in the cache, no leftovers of the builds.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path)) {
    ++files;
    CHECK(e.path().extension() == ".so");
  }
  CHECK(files == 1);
}
