// StagedProblem::set_threads and compile_native: evaluations spread over threads, and evaluations
// by native code, give bitwise the results of one thread of the interpreter, on the flat NLP and
// on the stage view.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <tuple>

#include "belay/nlp/stage_structure.hpp"
#include "belay/nlp/staged.hpp"

using namespace belay;
using nlp::StagedProblem;
using sym::Expr;
using sym::VectorX;

namespace {

// A damped pendulum on K stages, x = (angle, rate), u = torque, a free gain p:
//   x_{k+1} = x_k + h (rate, -sin(angle) - p rate + u),  |u| sin(angle) <= 1 as a path row,
//   cost (angle - 1)^2 + u^2 cos(rate) per stage, and a final row angle * rate = 0.
struct Pendulum {
  const int K;
  int x(int k) const { return 3 * k; }
  int u(int k) const { return 3 * k + 2; }
  int p() const { return 3 * (K - 1) + 2; }
  int n() const { return p() + 1; }

  explicit Pendulum(int stages) : K(stages), nlp(3 * (stages - 1) + 3) {
    const VectorX X = sym::symbols("x", 2), U = sym::symbols("u", 1), XN = sym::symbols("xn", 2),
                  P = sym::symbols("p", 1);
    const double h = 0.05;
    VectorX dyn(2);
    dyn[0] = X[0] + h * X[1] - XN[0];
    dyn[1] = X[1] + h * (-sym::sin(X[0]) - P[0] * X[1] + U[0]) - XN[1];
    VectorX all(6);
    all << X[0], X[1], U[0], XN[0], XN[1], P[0];
    const int d = nlp.add_block("dynamics", all, VectorX(0), nullptr, dyn);
    VectorX zp(3);
    zp << X[0], X[1], U[0];
    VectorX row(1);
    row[0] = U[0] * sym::sin(X[0]);
    const Expr cost = (X[0] - 1.0) * (X[0] - 1.0) + U[0] * U[0] * sym::cos(X[1]);
    const int path = nlp.add_block("path", zp, VectorX(0), &cost, row);
    VectorX fin(1);
    fin[0] = X[0] * X[1];
    const int final = nlp.add_block("final", X, VectorX(0), nullptr, fin);
    for (int k = 0; k + 1 < K; ++k) {
      nlp.add_instance(d, {x(k), x(k) + 1, u(k), x(k + 1), x(k + 1) + 1, p()}, {}, {0, 0}, {0, 0});
      nlp.add_instance(path, {x(k), x(k) + 1, u(k)}, {}, {-1}, {1});
    }
    nlp.add_instance(final, {x(K - 1), x(K - 1) + 1}, {}, {0}, {0});
    std::vector<StagedProblem::StageDeclaration> st;
    for (int k = 0; k + 1 < K; ++k) st.push_back({{x(k), 2}, {u(k), 1}});
    st.push_back({{x(K - 1), 2}, {}});
    nlp.declare_stages(std::move(st), {p(), 1}, true);
    nlp.finalize();
  }
  StagedProblem nlp;
};

std::vector<double> random_vector(std::size_t n, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> d(-2, 2);
  std::vector<double> v(n);
  for (double& e : v) e = d(gen);
  return v;
}

// Everything the problem evaluates at (x, lambda), flat and per stage.
struct Values {
  double f = 0;
  std::vector<double> grad, g, jac, hess;
  std::vector<nlp::StageBlocks> blocks;
};

Values evaluate(StagedProblem& p, const std::vector<double>& x, const std::vector<double>& lambda) {
  Values v;
  v.grad.resize(static_cast<std::size_t>(p.n_var()));
  v.g.resize(static_cast<std::size_t>(p.n_con()));
  v.jac.resize(static_cast<std::size_t>(p.jacobian_pattern().nnz()));
  v.hess.resize(static_cast<std::size_t>(p.hessian_pattern().nnz()));
  REQUIRE(p.eval_f(x, v.f));
  REQUIRE(p.eval_grad_f(x, v.grad));
  REQUIRE(p.eval_g(x, v.g));
  REQUIRE(p.eval_jac_g(x, v.jac));
  REQUIRE(p.eval_hessian(x, 0.7, lambda, v.hess));
  nlp::StageStructure* ss = p.stage_structure();
  REQUIRE(ss != nullptr);
  v.blocks = ss->make_blocks();
  REQUIRE(ss->eval_values(x, v.blocks));
  REQUIRE(ss->eval_jacobians(x, v.blocks));
  REQUIRE(ss->eval_hessians(x, 0.7, lambda, v.blocks));
  return v;
}

void require_identical(const Values& a, const Values& b) {
  CHECK(a.f == b.f);
  // The flat vectors: gradient, rows, Jacobian and Hessian values.
  CHECK(std::tie(a.grad, a.g, a.jac, a.hess) == std::tie(b.grad, b.g, b.jac, b.hess));
  REQUIRE(a.blocks.size() == b.blocks.size());
  for (std::size_t k = 0; k < a.blocks.size(); ++k) {
    INFO("stage " << k);
    CHECK(a.blocks[k].cost == b.blocks[k].cost);
    CHECK(a.blocks[k].g == b.blocks[k].g);
    CHECK(a.blocks[k].dynamics == b.blocks[k].dynamics);
    CHECK(a.blocks[k].gradient == b.blocks[k].gradient);
    CHECK(a.blocks[k].g_jacobian == b.blocks[k].g_jacobian);
    CHECK(a.blocks[k].dynamics_jacobian == b.blocks[k].dynamics_jacobian);
    CHECK(a.blocks[k].hessian == b.blocks[k].hessian);
  }
}

struct TempDir {
  std::filesystem::path path = std::filesystem::temp_directory_path() /
                               ("belay-test-nlp-native-" + std::to_string(::getpid()));
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

// StagedProblem::set_parallel_threshold for one scope (it is process-wide).
struct Threshold {
  const double before = StagedProblem::parallel_threshold();
  explicit Threshold(double seconds) { StagedProblem::set_parallel_threshold(seconds); }
  ~Threshold() { StagedProblem::set_parallel_threshold(before); }
  Threshold(const Threshold&) = delete;
  Threshold& operator=(const Threshold&) = delete;
};

}  // namespace

TEST_CASE("StagedProblem: evaluations on several threads equal one thread's, bitwise",
          "[nlp][threads]") {
  Pendulum pend(41);
  StagedProblem& p = pend.nlp;
  const auto x = random_vector(static_cast<std::size_t>(p.n_var()), 5);
  const auto lambda = random_vector(static_cast<std::size_t>(p.n_con()), 6);
  REQUIRE(p.set_threads(1) == 1);
  const Values one = evaluate(p, x, lambda);
  // Every call split over the threads (threshold 0), calls split once they took 2e-4 s serially
  // (the default: this small problem's calls mostly stay serial), none split.
  for (double threshold : {0.0, 2e-4, 1e9}) {
    const Threshold scope(threshold);
    for (int n : {2, 3, 7}) {
      INFO(n << " threads, threshold " << threshold << " s");
      REQUIRE(p.set_threads(n) == n);
      for (int repeat = 0; repeat < 3; ++repeat) require_identical(evaluate(p, x, lambda), one);
    }
  }
  const Threshold scope(0);
  // Back to one thread, and a problem too small to split (fewer stages than twice the threads).
  CHECK(p.set_threads(1) == 1);
  require_identical(evaluate(p, x, lambda), one);
  Pendulum small(3);
  CHECK(small.nlp.set_threads(4) == 4);
  const auto xs = random_vector(static_cast<std::size_t>(small.nlp.n_var()), 7);
  const auto ls = random_vector(static_cast<std::size_t>(small.nlp.n_con()), 8);
  const Values s4 = evaluate(small.nlp, xs, ls);
  small.nlp.set_threads(1);
  require_identical(evaluate(small.nlp, xs, ls), s4);
  // Out of range: clamped.
  CHECK(p.set_threads(0) == 1);
  CHECK(p.set_threads(1000) == 64);
}

TEST_CASE("StagedProblem: a non-finite stage block is reported from any thread", "[nlp][threads]") {
  // The stage view's Hessians flag a non-finite block in a buffer of the calling thread, which
  // the workers must write too (not their own thread_local copies).
  Pendulum pend(41);
  StagedProblem& p = pend.nlp;
  auto x = random_vector(static_cast<std::size_t>(p.n_var()), 21);
  const auto lambda = random_vector(static_cast<std::size_t>(p.n_con()), 22);
  x[static_cast<std::size_t>(pend.x(35))] = std::numeric_limits<double>::infinity();  // late stage
  nlp::StageStructure* ss = p.stage_structure();
  REQUIRE(ss != nullptr);
  auto blocks = ss->make_blocks();
  const Threshold split_every_call(0);
  for (int n : {1, 2, 3}) {
    INFO(n << " threads");
    REQUIRE(p.set_threads(n) == n);
    CHECK_FALSE(ss->eval_hessians(x, 0.7, lambda, blocks));
    CHECK_FALSE(ss->eval_jacobians(x, blocks));
  }
  p.set_threads(1);
}

TEST_CASE("StagedProblem: the parallel threshold", "[nlp][threads]") {
  CHECK(StagedProblem::parallel_threshold() == 2e-4);  // the default
  {
    const Threshold scope(0.5);
    CHECK(StagedProblem::parallel_threshold() == 0.5);
  }
  CHECK(StagedProblem::parallel_threshold() == 2e-4);
  CHECK_THROWS_WITH(StagedProblem::set_parallel_threshold(-1),
                    Catch::Contains("set_parallel_threshold") && Catch::Contains("-1"));
  CHECK_THROWS(StagedProblem::set_parallel_threshold(std::nan("")));
  CHECK(StagedProblem::parallel_threshold() == 2e-4);
}

TEST_CASE("StagedProblem: set_threads needs a finalized problem", "[nlp][threads]") {
  StagedProblem p(2);
  CHECK_THROWS_WITH(p.set_threads(2), Catch::Contains("set_threads"));
}

TEST_CASE("StagedProblem::compile_native: native block functions give the interpreter's bits",
          "[nlp][jit]") {
  TempDir dir;
  sym::Function::JitOptions opt;
  opt.cache_dir = dir.path.string();
  Pendulum pend(21);
  StagedProblem& p = pend.nlp;
  const auto x = random_vector(static_cast<std::size_t>(p.n_var()), 15);
  const auto lambda = random_vector(static_cast<std::size_t>(p.n_con()), 16);
  const Values interpreted = evaluate(p, x, lambda);
  CHECK_FALSE(p.is_native());
  const auto report = p.compile_native(opt, 3);
  CHECK(p.is_native());
  // dynamics: rows, Jacobian, Hessian; path: cost, gradient, rows, Jacobian, Hessian; final: 3.
  CHECK(report.functions == 11);
  CHECK(report.instructions > 50);
  CHECK(report.seconds >= 0);
  require_identical(evaluate(p, x, lambda), interpreted);
  REQUIRE(p.set_threads(3) == 3);
  {
    const Threshold split_every_call(0);
    require_identical(evaluate(p, x, lambda), interpreted);
  }
  // Nothing is left to compile a second time.
  CHECK(p.compile_native(opt).functions == 0);
}

TEST_CASE("StagedProblem::compile_native: a Function block is compiled once, cost and rows alike",
          "[nlp][jit]") {
  TempDir dir;
  sym::Function::JitOptions opt;
  opt.cache_dir = dir.path.string();
  const VectorX z = sym::symbols("z", 2), q = sym::symbols("q", 1);
  VectorX rows(1);
  rows[0] = sym::sin(z[0]) * z[1] - q[0];
  VectorX cost(1);
  cost[0] = z[0] * z[0] * sym::cos(z[1]);
  const sym::Function f("block", {{"z", z}, {"p", q}}, {{"cost", cost}, {"g", rows}});
  StagedProblem p(3);
  const int b = p.add_block("fn", f);
  p.add_instance(b, {0, 1}, {0.5}, {0}, {0});
  p.add_instance(b, {1, 2}, {-0.25}, {-1}, {1});
  p.finalize();
  const auto x = random_vector(3, 21);
  const std::vector<double> lambda{0.3, -1.7};
  auto values = [&] {
    std::vector<double> out(1 + 3 + 2 + 4 + static_cast<std::size_t>(p.hessian_pattern().nnz()));
    double fx = 0;
    REQUIRE(p.eval_f(x, fx));
    out[0] = fx;
    std::span<double> o(out);
    REQUIRE(p.eval_grad_f(x, o.subspan(1, 3)));
    REQUIRE(p.eval_g(x, o.subspan(4, 2)));
    REQUIRE(p.eval_jac_g(x, o.subspan(6, 4)));
    REQUIRE(p.eval_hessian(x, 1.3, lambda, o.subspan(10)));
    return out;
  };
  REQUIRE(p.jacobian_pattern().nnz() == 4);
  const auto before = values();
  // The Function itself (cost and rows), its cost gradient, its Jacobian, its Hessian.
  CHECK(p.compile_native(opt).functions == 4);
  CHECK(values() == before);
}

TEST_CASE(
    "StagedProblem::compile_native: a compiler that fails names the block, and the problem "
    "keeps evaluating as before",
    "[nlp][jit]") {
  TempDir dir;
  sym::Function::JitOptions opt;
  opt.cache_dir = dir.path.string();
  opt.compiler = "/nonexistent/belay-no-such-cc";
  Pendulum pend(5);
  StagedProblem& p = pend.nlp;
  const auto x = random_vector(static_cast<std::size_t>(p.n_var()), 31);
  const auto lambda = random_vector(static_cast<std::size_t>(p.n_con()), 32);
  const Values before = evaluate(p, x, lambda);
  CHECK_THROWS_WITH(p.compile_native(opt, 2), Catch::Contains("native code for block '") &&
                                                  Catch::Contains("belay-no-such-cc"));
  CHECK_FALSE(p.is_native());
  require_identical(evaluate(p, x, lambda), before);
  StagedProblem unfinished(2);
  CHECK_THROWS_WITH(unfinished.compile_native({}), Catch::Contains("compile_native"));
}
