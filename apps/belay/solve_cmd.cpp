#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "belay/run/phases.hpp"
#include "belay/run/result.hpp"
#include "belay/run/result_file.hpp"
#include "belay/run/setup.hpp"
#include "belay/run/stop.hpp"
#include "commands.hpp"

namespace belay::app {

namespace {
// One line per fitted guess (run/guess_fit.hpp), and the same as JSON for result.json.
nlohmann::json report_guess_fits(const std::vector<run::GuessFit>& fits) {
  nlohmann::json out = nlohmann::json::array();
  for (const run::GuessFit& f : fits) {
    const nlp::ControlFitReport& r = f.report;
    std::cout << fmt::format(
        "belay: guess controls fitted{} on {} stages ({} iterations): largest row miss {:.3g} -> "
        "{:.3g}, sum of squares {:.3g} -> {:.3g}\n",
        f.phase.empty() ? "" : " (phase " + f.phase + ")", r.stages, r.iterations,
        r.max_miss_before, r.max_miss_after, r.sum_squares_before, r.sum_squares_after);
    out.push_back({{"phase", f.phase},
                   {"stages", r.stages},
                   {"iterations", r.iterations},
                   {"max_miss_before", r.max_miss_before},
                   {"max_miss_after", r.max_miss_after},
                   {"sum_squares_before", r.sum_squares_before},
                   {"sum_squares_after", r.sum_squares_after}});
  }
  return out;
}

struct SolveArgs {
  std::string file;
  std::vector<std::string> sets;
  std::string out = "out";
  std::string warm;                      // a result.json to start from
  std::string guess_from;                // a result.json on another grid, resampled into the guess
  std::vector<double> continuation;      // coarsening factors, coarsest first
  std::vector<std::string> coarse_sets;  // overrides of the coarse levels only
  bool warm_duals = false;
  double time_limit = 0;  // s of wall time for the solve; 0: none
  int threads = 1;        // for the NLP's evaluations
  bool jit = false;       // the NLP's block functions as native code
  sym::Function::JitOptions jit_options;
};
}  // namespace

Command add_solve(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("solve", "Solve a problem and write result.json and CSV trajectories");
  auto a = std::make_shared<SolveArgs>();
  cmd->add_option("problem", a->file, "Problem config (YAML)")->required();
  cmd->add_option("--set", a->sets, "Override a config value: key.path=value")->take_all();
  cmd->add_option("-o,--output", a->out, "Output directory")->capture_default_str();
  cmd->add_option("--warm-start", a->warm,
                  "Start from a saved result.json (its decision vector) instead of the config's "
                  "guess, e.g. the solution of a relaxed problem with the same horizon");
  cmd->add_option(
      "--guess-from", a->guess_from,
      "Start from a saved result.json of the same model and schedule actions on another "
      "grid (e.g. a coarse solve: mesh continuation), resampled onto this problem's "
      "nodes as its initial guess");
  cmd->add_option("--continuation", a->continuation,
                  "Mesh continuation: first solve the problem on grids coarsened by these factors "
                  "(comma-separated, coarsest first, e.g. 0.25,0.5: each schedule span's intervals "
                  "times the factor), each started from the one before, then this problem from the "
                  "last (as --guess-from). Their results go to OUTPUT/continuation_I/")
      ->delimiter(',');
  cmd->add_option("--coarse-set", a->coarse_sets,
                  "With --continuation, override a config value on the coarse grids only "
                  "(key.path=value), e.g. a regularization the problem itself does not have")
      ->take_all();
  cmd->add_flag("--warm-duals", a->warm_duals,
                "With --warm-start, also its multipliers (the problem must have the same rows)");
  cmd->add_option("--time-limit", a->time_limit,
                  "Stop the solve at the end of the iteration that passes S seconds of wall time: "
                  "result.json then holds the last iterate, status time_limit, and the exit code "
                  "is 124")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", a->threads,
                  "Evaluate the NLP's functions and derivatives on N threads (the same results "
                  "as on one). The solver's linear algebra has its own setting: the riccati "
                  "solver's option threads; Ipopt's MUMPS runs on one")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_flag("--jit", a->jit,
                "Evaluate the NLP's block functions (and a --continuation's coarse levels') as "
                "native code: C built by the system compiler once and cached ($BELAY_JIT_CACHE, "
                "else ~/.cache/belay/jit). With the "
                "default flags the values are the interpreter's to the last bit, so the "
                "iterates are the same, only faster");
  cmd->add_option("--jit-compiler", a->jit_options.compiler, "With --jit: the C compiler")
      ->capture_default_str();
  cmd->add_option("--jit-flags", a->jit_options.flags,
                  "With --jit: its optimization flags (-ffp-contract=off is always added)")
      ->capture_default_str();
  cmd->footer(
      "Exit codes: 0 converged, 1 failed (result.json marked failed), 2 bad input (nothing "
      "solved), 124 time limit, 130 SIGINT, 143 SIGTERM. A first SIGINT or SIGTERM stops the "
      "solve at the end of the current iteration and writes its last iterate (status "
      "interrupted); a second one ends the process at once.");
  return [a] {
    const auto start = std::chrono::steady_clock::now();
    plugin::Registry registry;
    run::Setup s = run::load_setup(a->file, a->sets, registry);
    if (!s.solver) throw std::invalid_argument(a->file + ": the config has no 'solver' section");
    if (!a->guess_from.empty()) {
      if (!a->warm.empty())
        throw std::invalid_argument("--guess-from and --warm-start exclude each other");
      if (!s.problem) throw std::invalid_argument("--guess-from needs a problem without phases");
      const nlohmann::json saved = run::read_result(a->guess_from);
      try {
        s.problem->set_guess(run::guess_from_result(saved, *s.problem));
        s.problem->validate();
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(a->guess_from + ": " + e.what());
      }
    }
    // --jit and --threads, for every NLP this command solves (the coarse levels too).
    auto prepare = [&a](nlp::StagedProblem& nlp) {
      if (a->jit) {
        const auto r = nlp.compile_native(a->jit_options);
        std::cout << fmt::format(
            "belay: native code for {} block functions ({} instructions), {:.3f} s\n", r.functions,
            r.instructions, r.seconds);
      }
      if (a->threads > 1) {
        const int used = nlp.set_threads(a->threads);
        std::cout << fmt::format("belay: evaluations on {} thread{}\n", used, used > 1 ? "s" : "");
      }
    };
    nlohmann::json continuation;   // one entry per coarse solve
    std::string coarse_file;       // the last coarse result
    double continuation_time = 0;  // s spent on the coarse solves (not setup)
    if (!a->coarse_sets.empty() && a->continuation.empty())
      throw std::invalid_argument("--coarse-set needs --continuation");
    if (!a->continuation.empty()) {
      const auto coarse_start = std::chrono::steady_clock::now();
      if (!a->warm.empty() || !a->guess_from.empty())
        throw std::invalid_argument("--continuation excludes --warm-start and --guess-from");
      if (!s.problem) throw std::invalid_argument("--continuation needs a problem without phases");
      for (std::size_t i = 1; i < a->continuation.size(); ++i)
        if (!(a->continuation[i] > a->continuation[i - 1]))
          throw std::invalid_argument("--continuation: the factors must increase (coarsest first)");
      std::optional<nlohmann::json> previous;
      for (std::size_t i = 0; i < a->continuation.size(); ++i) {
        std::vector<std::string> sets = a->sets;
        for (auto& o : run::coarse_overrides(*s.problem, a->continuation[i]))
          sets.push_back(std::move(o));
        sets.insert(sets.end(), a->coarse_sets.begin(), a->coarse_sets.end());
        run::Setup c = run::load_setup(a->file, sets, registry);
        if (previous) {
          c.problem->set_guess(run::guess_from_result(*previous, *c.problem));
          c.problem->validate();
        }
        std::vector<run::GuessFit> cfits;
        auto cd = run::transcribe(c, &cfits);
        const nlohmann::json coarse_fits = report_guess_fits(cfits);
        prepare(cd->nlp());
        const nlp::Result cr = c.solver->solve(cd->nlp());
        const std::string dir = a->out + "/continuation_" + std::to_string(i);
        run::SolveInfo ci;
        if (!cfits.empty()) ci.guess_fit = coarse_fits;
        if (previous) ci.guess_from = std::filesystem::absolute(coarse_file).string();
        run::write_result(dir, c, *cd, cr, ci);
        std::cout << fmt::format(
            "belay: continuation {} ({} intervals): {} after {} iterations, objective {:.10g}, "
            "{:.3f} s\n",
            i, c.problem->horizon().intervals, cr.stats.status, cr.stats.iterations,
            cr.stats.objective, cr.stats.wall_time);
        std::cout.flush();
        continuation.push_back({{"factor", a->continuation[i]},
                                {"intervals", c.problem->horizon().intervals},
                                {"status", cr.stats.status},
                                {"iterations", cr.stats.iterations},
                                {"objective", cr.stats.objective},
                                {"wall_time", cr.stats.wall_time},
                                {"file", dir + "/result.json"}});
        coarse_file = dir + "/result.json";
        previous = run::read_result(coarse_file);
      }
      s.problem->set_guess(run::guess_from_result(*previous, *s.problem));
      s.problem->validate();
      continuation_time =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - coarse_start).count();
    }
    std::vector<run::GuessFit> fits;
    auto disc = run::transcribe(s, &fits);
    const nlohmann::json guess_fits = report_guess_fits(fits);
    auto& nlp = disc->nlp();
    prepare(nlp);
    const double setup_time =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() -
        continuation_time;
    // One line with the NLP's size before the solve: belay bench reads it when a run is killed.
    std::cout << fmt::format(
        "belay: {} variables, {} constraints, {} Jacobian and {} Hessian nonzeros, setup {:.3f} "
        "s\n",
        nlp.n_var(), nlp.n_con(), nlp.jacobian_pattern().nnz(), nlp.hessian_pattern().nnz(),
        setup_time);
    std::cout.flush();
    std::optional<nlp::Point> warm;
    if (!a->warm.empty()) {
      const nlohmann::json saved = run::read_result(a->warm);  // names the file when refused
      try {
        warm = run::warm_start_from(saved, nlp, a->warm_duals);
      } catch (const std::exception& e) {  // not this problem's sizes
        throw std::invalid_argument(a->warm + ": " + e.what());
      }
      std::cout << fmt::format("belay: warm start from {}{}\n", a->warm,
                               a->warm_duals ? " (with its multipliers)" : "");
    } else if (a->warm_duals) {
      throw std::invalid_argument("--warm-duals needs --warm-start");
    }
    // From here to the written result a first SIGINT / SIGTERM stops the solve, not the process.
    run::SolveStop stop(a->time_limit);
    nlp::Result r = s.solver->solve(nlp, warm ? &*warm : nullptr, stop.callback());
    // A signal that came after the backend converged does not undo the convergence.
    const std::string stopped = r.stats.success ? std::string() : stop.status();
    run::SolveInfo info;
    info.stopped = stopped;
    info.setup_time = setup_time;
    if (!a->guess_from.empty()) info.guess_from = std::filesystem::absolute(a->guess_from).string();
    if (!coarse_file.empty()) info.guess_from = std::filesystem::absolute(coarse_file).string();
    info.continuation = continuation;
    if (!fits.empty()) info.guess_fit = guess_fits;
    if (warm) {
      info.warm_start = std::filesystem::absolute(a->warm).string();
      info.warm_duals = a->warm_duals;
    }
    run::write_result(a->out, s, *disc, r, info);
    std::cout << fmt::format(
        "belay: {} after {} iterations, objective {:.10g}, violation {:.3g}, {:.3f} s ({:.3f} s in "
        "evaluations)\n",
        stopped.empty() ? r.stats.status : stopped + " (" + r.stats.status + ")",
        r.stats.iterations, r.stats.objective, r.stats.constraint_violation, r.stats.wall_time,
        r.stats.eval_time);
    std::cout << fmt::format("belay: result written to {}/result.json{}\n", a->out,
                             r.stats.success   ? ""
                             : stopped.empty() ? " (marked failed)"
                                               : " (marked " + stopped + ")");
    if (!stopped.empty()) return stop.exit_code();
    return r.stats.success ? 0 : 1;
  };
}

}  // namespace belay::app
