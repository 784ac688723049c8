// Concurrency: one Function evaluated from several threads, each with its own
// Workspace, gives bit-identical results; expressions can be built concurrently.
#include <catch2/catch.hpp>

#include <atomic>
#include <cmath>
#include <cstring>
#include <random>
#include <span>
#include <thread>
#include <vector>

#include "belay/sym/function.hpp"
#include "fd.hpp"
#include "pendulum.hpp"

using belay::sym::Expr;
using belay::sym::Function;
using belay::sym::VectorX;
using namespace symtest;
namespace pd = symtest::pendulum;

namespace {

constexpr int kThreads = 4;
constexpr int kEvals = 300;  // per thread

// Lagrangian Hessian of the pendulum inverse dynamics: inputs z (9), lambda (3).
Function pendulum_hessian() {
  VectorX z = belay::sym::symbols("z", 9);
  using E3 = pd::Vec3<Expr>;
  const E3 tau =
      pd::inverse_dynamics<Expr>(E3(z(0), z(1), z(2)), E3(z(3), z(4), z(5)), E3(z(6), z(7), z(8)));
  VectorX t(3);
  t << tau(0), tau(1), tau(2);
  const Function f("pendulum_threads", {{"z", z}}, {{"tau", t}});
  return f.lagrangian_hessian({0}, -1, 0);
}

std::vector<Vec> make_inputs(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Vec> v;
  for (int i = 0; i < n; ++i) {
    Vec a = random_vec(rng, 9, -2, 2);
    const Vec l = random_vec(rng, 3);
    a.insert(a.end(), l.begin(), l.end());
    v.push_back(a);
  }
  return v;
}

// Evaluates h at every input (z = first 9 numbers, lambda = last 3), unchecked path.
std::vector<double> run_unchecked(const Function& h, const std::vector<Vec>& inputs) {
  Function::Workspace ws =
      h.workspace();  // (no Catch assertions here: also runs in worker threads)
  const std::size_t nout = static_cast<std::size_t>(h.nnz_out(0));
  std::vector<double> out(inputs.size() * nout);
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const double* in[2] = {inputs[k].data(), inputs[k].data() + 9};
    double* o[1] = {out.data() + k * nout};
    h.eval(in, o, ws.work.data());
  }
  return out;
}

// Same through the checked span interface.
std::vector<double> run_checked(const Function& h, const std::vector<Vec>& inputs) {
  Function::Workspace ws;
  const std::size_t nout = static_cast<std::size_t>(h.nnz_out(0));
  std::vector<double> out(inputs.size() * nout);
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const std::span<const double> in[2] = {std::span<const double>(inputs[k].data(), 9),
                                           std::span<const double>(inputs[k].data() + 9, 3)};
    const std::span<double> o[1] = {std::span<double>(out.data() + k * nout, nout)};
    h.eval(in, o, ws);
  }
  return out;
}

}  // namespace

TEST_CASE("multi-threaded evaluation is bit-identical to single-threaded", "[threads]") {
  const Function h = pendulum_hessian();
  const auto inputs = make_inputs(kEvals, 21);
  REQUIRE(h.workspace().work.size() >= h.n_work());
  const std::vector<double> reference = run_unchecked(h, inputs);
  REQUIRE(run_checked(h, inputs) == reference);

  std::vector<std::vector<double>> results(kThreads);
  std::atomic<int> go{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      go.fetch_add(1);
      while (go.load() < kThreads) std::this_thread::yield();  // start together
      // Each thread walks through the inputs several times, half of them checked.
      std::vector<double> r;
      for (int rep = 0; rep < 3; ++rep)
        r = (t % 2 == 0) ? run_unchecked(h, inputs) : run_checked(h, inputs);
      results[static_cast<std::size_t>(t)] = std::move(r);
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < kThreads; ++t) {
    INFO("thread " << t);
    const auto& r = results[static_cast<std::size_t>(t)];
    REQUIRE(r.size() == reference.size());
    CHECK(std::memcmp(r.data(), reference.data(), r.size() * sizeof(double)) == 0);
  }
}

TEST_CASE("copies of a Function share the compiled model and evaluate the same", "[threads]") {
  const Function h = pendulum_hessian();
  const Function copy = h;  // NOLINT(performance-unnecessary-copy-initialization)
  const auto inputs = make_inputs(20, 22);
  CHECK(run_unchecked(copy, inputs) == run_unchecked(h, inputs));
}

TEST_CASE("building expressions from several threads is safe and still hash-conses", "[threads]") {
  VectorX x = belay::sym::symbols("x", 4);
  std::vector<std::vector<Expr>> built(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      std::vector<Expr> mine;
      for (int i = 0; i < 200; ++i) {
        // The same expressions in every thread.
        Expr e = sin(x(i % 4)) * cos(x((i + 1) % 4)) + Expr(static_cast<double>(i));
        e = e * e + exp(x((i + 2) % 4) * Expr(0.5));
        mine.push_back(e);
        // And some private garbage that is created and dropped.
        Expr g = x(0);
        for (int k = 0; k < 5; ++k) g = tanh(g + Expr(1000.0 * (t + 1) + i + 0.25 * k));
      }
      built[static_cast<std::size_t>(t)] = std::move(mine);
    });
  for (auto& th : threads) th.join();
  for (int t = 1; t < kThreads; ++t)
    for (std::size_t i = 0; i < built[0].size(); ++i)
      CHECK(built[static_cast<std::size_t>(t)][i].is_same(built[0][i]));
  // Compiled and evaluated, it is the same as a serial build.
  VectorX out(static_cast<Eigen::Index>(built[0].size()));
  for (std::size_t i = 0; i < built[0].size(); ++i) out(static_cast<Eigen::Index>(i)) = built[0][i];
  const Function f("concurrent_build", {{"x", x}}, {{"y", out}});
  const Vec y = f({{0.1, 0.2, 0.3, 0.4}})[0];
  CHECK(close(y[0], std::pow(std::sin(0.1) * std::cos(0.2), 2) + std::exp(0.15), 1e-12));
}

TEST_CASE("several threads build and compile their own Functions at once", "[threads]") {
  std::vector<double> results(kThreads);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back([&, t] {
      const Function h = pendulum_hessian();
      const auto inputs = make_inputs(5, 23);
      const auto r = run_unchecked(h, inputs);
      results[static_cast<std::size_t>(t)] = r[3];
    });
  for (auto& th : threads) th.join();
  for (int t = 1; t < kThreads; ++t) CHECK(results[static_cast<std::size_t>(t)] == results[0]);
}
