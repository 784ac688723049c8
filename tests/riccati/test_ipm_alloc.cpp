// An iteration of the riccati interior-point solver allocates nothing once its buffers exist
// (issue: "every buffer sized before the first iteration, no allocation inside it"): the
// evaluations, the Newton system's assembly, the recursion, the solves with their refinement,
// the line search with its second-order corrections and the convergence tests all reuse the
// method's buffers. Counted with replaced operator new and malloc, between two calls of the
// iteration callback; the first iterations may size buffers that are made on first use.
#include <belay/plugin.hpp>
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "belay/riccati/solver.hpp"
#include "belay/run/setup.hpp"
// Last: its malloc replacements must follow the system headers' declarations (mm_malloc.h).
#include "../support/counting_alloc.hpp"

using namespace belay;

namespace {

plugin::Registry& registry() {
  static plugin::Registry r(plugin::SearchOptions::only({BELAY_TEST_PLUGIN_DIR}));
  return r;
}

// Allocations per iteration of a riccati solve of `file` (entry i: between the callbacks of
// iterations i - 1 and i; entry 0: the setup up to iteration 0's callback).
std::vector<long> allocations_per_iteration(const std::string& file, nlp::Result& result,
                                            const nlp::OptionMap& extra = {}) {
  run::Setup setup =
      run::load_setup(std::string(BELAY_TEST_SOURCE_DIR) + "/" + file, {}, registry());
  auto disc = setup.transcription->transcribe(*setup.problem, setup.integrator);
  nlp::OptionMap o{{"tol", 1e-8}, {"print_level", 0L}};
  for (const auto& [k, v] : extra) o[k] = v;
  riccati::InteriorPoint solver(o);
  std::vector<long> per;
  per.reserve(10000);
  long last = 0;
  const nlp::IterationCallback cb = [&](int, double, double, double) {
    belay_test::counting = false;
    per.push_back(belay_test::allocations - last);
    last = belay_test::allocations;
    belay_test::counting = true;
    return true;
  };
  belay_test::allocations = 0;
  belay_test::counting = true;
  result = solver.solve(disc->nlp(), nullptr, cb);
  belay_test::counting = false;
  return per;
}

std::string listing(const std::vector<long>& per) {
  std::string s;
  for (std::size_t i = 0; i < per.size(); ++i)
    if (per[i] != 0) s += " it " + std::to_string(i) + ": " + std::to_string(per[i]) + ";";
  return s;
}

}  // namespace

TEST_CASE("the allocation counter sees the solver's setup", "[riccati][alloc]") {
  nlp::Result r;
  const std::vector<long> per =
      allocations_per_iteration("benchmarks/problems/cart_pole_n25.yaml", r);
  REQUIRE(!per.empty());
  CHECK(per[0] > 100);  // the problem's blocks, the stage QP, the recursion's buffers
}

TEST_CASE("riccati solver: iterations do not allocate", "[riccati][alloc]") {
  // B1 (a fixed final state as the recursion's border), B3 (a free horizon: a global parameter;
  // a finer rank_tol tried after a residual), B4 (inequality rows condensed with slacks), the
  // short rappelling jump's first 45 iterations (stage rows pushed back, inertia corrections,
  // second-order corrections; GMRES refinement), and the first 60 iterations of the full jump
  // (the watchdog at iteration 35). Not a restoration phase: entering one makes the phase's
  // vectors, and the first one its Newton system (the short jump's comes at 47, the jump's at
  // 82).
  struct Case {
    const char* file;
    nlp::OptionMap options;
    bool converges;
  };
  const nlp::OptionMap jump{{"tol", 1e-3}, {"constr_viol_tol", 1e-3}, {"max_iter", 60L}};
  for (const Case& c : {Case{"benchmarks/problems/cart_pole_n25.yaml", {}, true},
                        Case{"benchmarks/problems/brachistochrone.yaml", {}, true},
                        Case{"benchmarks/problems/hanging_chain.yaml", {}, true},
                        Case{"tests/cli/data/mini_jump_improved.yaml", {{"max_iter", 45L}}, false},
                        Case{"examples/rappelling/jump_improved.yaml", jump, false}}) {
    nlp::Result r;
    const std::vector<long> per = allocations_per_iteration(c.file, r, c.options);
    INFO(c.file << ": " << r.stats.status << " in " << r.stats.iterations
                << " iterations; allocations:" << listing(per));
    CHECK(r.stats.success == c.converges);
    CHECK(r.stats.iterations > 5);
    // Iteration 0 is the setup, iteration 1 the first Newton step (some of the recursion's and
    // the line search's scratch is sized on first use); from then on nothing.
    long later = 0;
    for (std::size_t i = 2; i < per.size(); ++i) later += per[i];
    CHECK(later == 0);
  }
}

TEST_CASE("riccati solver: iterations on two threads do not allocate", "[riccati][alloc]") {
  // The stage loops' hand-over to the worker and its chunks (the worker's scratch grows in the
  // first iterations, as the caller's does).
  for (const char* file :
       {"benchmarks/problems/cart_pole_n25.yaml", "tests/cli/data/mini_jump_improved.yaml"}) {
    nlp::Result r;
    const std::vector<long> per =
        allocations_per_iteration(file, r, {{"max_iter", 45L}, {"threads", 2L}});
    INFO(file << ": " << r.stats.status << " in " << r.stats.iterations
              << " iterations; allocations:" << listing(per));
    CHECK(r.stats.iterations > 5);
    long later = 0;
    for (std::size_t i = 2; i < per.size(); ++i) later += per[i];
    CHECK(later == 0);
  }
}
