// belay._belay — the C++ half of the Python package `belay` (python/belay): a thin layer over
// core/run (a problem from a config file or a Python dict, check, solve, result.json, replay),
// core/plugin (the plugin listing) and models/rbd (rbd.cpp).
//
// Documents cross the boundary as JSON text, the very text result.json holds, so that a result
// read from Python is the file `belay solve` writes; the pure-Python package turns it into dicts
// and numpy arrays that own their memory (nothing here hands out a view of C++ memory).
// C++ exceptions become the Python exceptions of belay/errors.py with the same messages as the
// command line prints (apps/belay/guarded.cpp): ConfigError (file, line, key path), PluginError,
// InvalidInput.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "belay/config/error.hpp"
#include "belay/config/json.hpp"
#include "belay/config/load.hpp"
#include "belay/nlp/fingerprint.hpp"
#include "belay/ocp/integrator.hpp"
#include "belay/ocp/model.hpp"
#include "belay/ocp/term.hpp"
#include "belay/plugin/registry.hpp"
#include "belay/rbd/model.hpp"
#include "belay/run/phases.hpp"
#include "belay/run/replay.hpp"
#include "belay/run/result.hpp"
#include "belay/run/result_file.hpp"
#include "belay/run/setup.hpp"
#include "belay/run/stop.hpp"

namespace py = pybind11;

namespace belay::python {
void add_rbd(py::module_& m);  // rbd.cpp
}

namespace {

using namespace belay;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

plugin::SearchOptions search_options(const std::vector<std::string>& plugin_dirs) {
  plugin::SearchOptions o;
  for (const auto& d : plugin_dirs) o.directories.emplace_back(d);
  return o;
}

// ---- Python values to config nodes ----

// A Python value as a config document: dicts are maps (in their order, which fixes the order of
// named terms and hence of the constraint rows), lists and tuples sequences, str quoted scalars,
// None null; numpy arrays and scalars through their tolist(). Every node is at `where` (e.g.
// "<dict>"), so errors read "<dict>: horizon.intervalz: ...". Self-containing or absurdly deep
// values are refused at the config loader's depth limit.
config::Node to_node(py::handle h, const config::Location& where, const std::string& key,
                     int depth) {
  using config::Node;
  if (depth > config::max_config_depth)
    throw config::ConfigError(where, key,
                              "nested deeper than " + std::to_string(config::max_config_depth) +
                                  " levels (a value that contains itself?)");
  auto at = [&](Node n) {
    n.set_location(where);
    return n;
  };
  if (h.is_none()) return Node::null(where);
  if (py::isinstance<py::bool_>(h)) return at(Node::from(h.cast<bool>()));
  if (py::isinstance<py::int_>(h)) {
    int overflow = 0;
    const long long v = PyLong_AsLongLongAndOverflow(h.ptr(), &overflow);
    if (overflow != 0)
      throw config::ConfigError(where, key,
                                "the integer " + py::repr(h).cast<std::string>() + " is too large");
    return at(Node::from(static_cast<std::int64_t>(v)));
  }
  if (py::isinstance<py::float_>(h)) return at(Node::from(h.cast<double>()));
  if (py::isinstance<py::str>(h)) return at(Node::from(h.cast<std::string>()));
  if (py::isinstance<py::dict>(h)) {
    Node map = Node::map(where);
    for (auto item : h.cast<py::dict>()) {
      if (!py::isinstance<py::str>(item.first))
        throw config::ConfigError(
            where, key, "the key " + py::repr(item.first).cast<std::string>() + " is not a string");
      const std::string name = item.first.cast<std::string>();
      map.set(name, to_node(item.second, where, config::join_key(key, name), depth + 1), where);
    }
    return map;
  }
  if (py::isinstance<py::list>(h) || py::isinstance<py::tuple>(h)) {
    Node seq = Node::sequence({}, where);
    std::size_t i = 0;
    for (auto item : h) {
      seq.push_back(to_node(item, where, config::index_key(key, i), depth + 1));
      ++i;
    }
    return seq;
  }
  if (py::hasattr(h, "tolist")) return to_node(h.attr("tolist")(), where, key, depth + 1);
  throw config::ConfigError(
      where, key,
      "a value of Python type '" +
          py::str(py::type::handle_of(h).attr("__name__")).cast<std::string>() +
          "': give None, a bool, int, float, str, list or dict");
}

// ---- problems ----

// A problem and what must stay alive with it: the registry (plugin libraries), the setup (the
// plugins' objects) and the NLP, transcribed once on first use. Members are destroyed in reverse
// order, the NLP (code of the transcription plugin) before the plugins. The mutex serializes
// what uses the NLP (check, solve, save), which runs with the GIL released.
struct State {
  explicit State(const std::vector<std::string>& plugin_dirs)
      : registry(search_options(plugin_dirs)) {}
  plugin::Registry registry;
  run::Setup setup;
  double setup_time = 0;  // s: config, plugins and problem, then plus the transcription
  std::unique_ptr<ocp::Discretization> disc;
  std::recursive_mutex mutex;  // recursive: a solve's callback may check() the same problem

  ocp::Discretization& discretization() {  // with the mutex held
    if (!disc) {
      const auto start = Clock::now();
      disc = run::transcribe(setup);  // with the config's guess fit (run/guess_fit.hpp), if any
      setup_time += seconds_since(start);
    }
    return *disc;
  }
};

// One NLP solve at a time in the process, whatever the problem: the backends are not reentrant
// (Debian's sequential MUMPS, under Ipopt, keeps its state in Fortran module variables and crashes
// when two factorizations run at once), and a run::SolveStop, which owns SIGINT and SIGTERM
// while it exists, may exist only once. Setups and transcriptions of different problems still run
// in parallel.
std::recursive_mutex solve_mutex;  // recursive: a callback that solves gets SolveStop's error

// A finished solve: what write_result needs, and its result.json text.
struct Solution {
  std::shared_ptr<State> state;
  run::Setup setup;  // the problem's, with the solver actually used
  nlp::Result result;
  run::SolveInfo info;
  std::string text;

  void save(const std::string& dir) {
    py::gil_scoped_release release;
    std::lock_guard lock(state->mutex);
    run::write_result(dir, setup, state->discretization(), result, info);
  }
};

class Problem {
 public:
  explicit Problem(std::shared_ptr<State> s) : state_(std::move(s)) {}

  // A config file with its base overlays and "key.path=value" overrides (belay solve's --set).
  static Problem load(const std::string& file, const std::vector<std::string>& overrides,
                      const std::vector<std::string>& plugin_dirs) {
    const auto start = Clock::now();
    auto s = std::make_shared<State>(plugin_dirs);
    {
      py::gil_scoped_release release;  // building a large model's functions takes a while
      s->setup = run::load_setup(file, overrides, s->registry);
    }
    s->setup_time = seconds_since(start);
    return Problem(std::move(s));
  }

  // A document from a Python dict, over base files (already resolved paths, merged in order).
  static Problem from_object(py::handle document, const std::string& origin,
                             const std::vector<std::string>& bases,
                             const std::vector<std::string>& overrides,
                             const std::vector<std::string>& plugin_dirs) {
    const auto start = Clock::now();
    config::Node doc = to_node(document, config::Location{origin, 0, 0}, "", 0);
    if (!doc.is_map())
      throw config::ConfigError(
          config::Location{origin, 0, 0}, "",
          "a problem is a dict (model, horizon, terms, ...), not " + doc.describe());
    if (!bases.empty()) {
      config::Node merged = config::Node::map(config::Location{origin, 0, 0});
      for (const auto& b : bases) config::merge(merged, config::load_file(b));
      config::merge(merged, doc);
      doc = std::move(merged);
    }
    config::apply_overrides(doc, overrides);
    auto s = std::make_shared<State>(plugin_dirs);
    {
      py::gil_scoped_release release;
      s->setup = run::build_setup(std::move(doc), s->registry);
    }
    s->setup_time = seconds_since(start);
    return Problem(std::move(s));
  }

  std::string config_yaml() const { return config::to_yaml(state_->setup.config); }
  std::string config_json() const { return config::to_json(state_->setup.config).dump(); }
  std::string file() const { return state_->setup.file.string(); }

  // `belay check --json`: sizes, stages, rows per term family, fingerprint.
  std::string check() {
    py::gil_scoped_release release;
    std::lock_guard lock(state_->mutex);
    auto& nlp = state_->discretization().nlp();
    json j = run::nlp_summary(nlp);
    j["fingerprint"] = nlp::fingerprint_hex(nlp);
    return j.dump();
  }

  // `belay solve`. The warm start is a result.json text (`warm_name` names it in messages); the
  // solver and its options replace the config's solver section for this solve (options alone are
  // merged over the config's). A first SIGINT / SIGTERM, or the time limit, stops the solve at the
  // end of the current iteration with the last iterate (status "interrupted" / "time_limit").
  // `callback(iteration, objective, inf_pr, inf_du)`, if not None, is called with the GIL held
  // once per iteration; False stops the solve, an exception stops it and propagates.
  // `threads` and `jit` are belay solve's --threads and --jit: the evaluations on that many
  // threads (1 .. 64), and the NLP's functions compiled to native code (once per Problem: the
  // objects are cached, and a later solve reuses the compiled functions).
  std::shared_ptr<Solution> solve(const std::optional<std::string>& warm_text,
                                  const std::string& warm_name, bool warm_duals,
                                  const std::optional<std::string>& solver_name,
                                  py::handle solver_options, double time_limit,
                                  const py::object& callback, int threads, bool jit) {
    if (!(time_limit >= 0) || !std::isfinite(time_limit))
      throw std::invalid_argument("time_limit must be a finite number of seconds >= 0, not " +
                                  std::to_string(time_limit));
    if (threads < 1 || threads > 64)
      throw std::invalid_argument("threads must be 1 .. 64, not " + std::to_string(threads));
    if (warm_duals && !warm_text) throw std::invalid_argument("warm_duals needs warm_start");
    auto sol = std::make_shared<Solution>();
    sol->state = state_;
    sol->setup = state_->setup;
    if (solver_name || !solver_options.is_none())
      replace_solver(sol->setup, solver_name, solver_options);
    if (!sol->setup.solver)
      throw std::invalid_argument(
          (state_->setup.file.empty() ? std::string("the problem") : state_->setup.file.string()) +
          ": the config has no 'solver' section (give solve(solver=...))");
    const std::optional<json> warm_doc =
        warm_text ? std::optional<json>(json::parse(*warm_text)) : std::nullopt;

    std::exception_ptr callback_error;  // rethrown once the GIL is held again
    {
      py::gil_scoped_release release;
      std::lock_guard lock(state_->mutex);
      auto& disc = state_->discretization();
      auto& nlp = disc.nlp();
      if (jit) nlp.compile_native(sym::Function::JitOptions{});  // throws naming the block
      nlp.set_threads(threads);
      std::optional<nlp::Point> warm;
      if (warm_doc) {
        try {
          warm = run::warm_start_from(*warm_doc, nlp, warm_duals);
        } catch (const std::exception& e) {  // not this problem's sizes
          throw std::invalid_argument(warm_name + ": " + e.what());
        }
        sol->info.warm_start = warm_name;
        sol->info.warm_duals = warm_duals;
      }
      // Captures by reference only: copying a py::object needs the GIL.
      auto next = [&](int it, double f, double pr, double du) {
        if (callback.is_none()) return true;
        py::gil_scoped_acquire acquire;
        try {
          const py::object go = callback(it, f, pr, du);
          return go.is_none() || go.cast<bool>();
        } catch (...) {
          callback_error = std::current_exception();
          return false;
        }
      };
      {
        std::lock_guard solving(solve_mutex);
        // From here to the result a first SIGINT / SIGTERM stops the solve, as in belay solve.
        run::SolveStop stop(time_limit);
        sol->result = sol->setup.solver->solve(nlp, warm ? &*warm : nullptr, stop.callback(next));
        // A signal that came after the backend converged does not undo the convergence.
        sol->info.stopped = sol->result.stats.success ? std::string() : stop.status();
      }
      sol->info.setup_time = state_->setup_time;
      if (!callback_error)
        sol->text = run::result_json(sol->setup, disc, sol->result, sol->info).dump();
    }
    if (callback_error) std::rethrow_exception(callback_error);
    return sol;
  }

 private:
  // The solver of `setup` replaced: the plugin `name` (else the config's) with `options` (merged
  // over the config's when the plugin is the config's). The config of the result says so.
  void replace_solver(run::Setup& setup, const std::optional<std::string>& name,
                      py::handle options) const {
    const config::Location here{"solve()", 0, 0};
    const config::Node* old = setup.config.find("solver");
    const config::Node* old_plugin = old ? old->find("plugin") : nullptr;
    const std::string old_name = old_plugin ? old_plugin->text() : "";
    const std::string plugin = name ? *name : old_name;
    if (plugin.empty())
      throw config::ConfigError(here, "solver.plugin",
                                "the config has no solver: give solve(solver=<plugin name>)");
    config::Node section = config::Node::map(here);
    section.set("plugin", config::Node::scalar(plugin, here, true), here);
    config::Node opts = config::Node::map(here);
    if (plugin == old_name && old && old->find("options")) opts = *old->find("options");
    if (!options.is_none()) {
      const config::Node given = to_node(options, here, "solver.options", 1);
      if (!given.is_map())
        throw config::ConfigError(here, "solver.options",
                                  "must be a dict of solver options, not " + given.describe());
      config::merge(opts, given);
    }
    section.set("options", opts, here);
    try {
      const plugin::PluginInfo& info = state_->registry.find(nlp::Solver::plugin_kind, plugin);
      setup.solver = state_->registry.create<nlp::Solver>(nlp::Solver::plugin_kind, plugin, opts,
                                                          "solver.options");
      std::erase_if(setup.plugins, [](const run::PluginUse& u) { return u.role == "solver"; });
      setup.plugins.push_back({"solver", info.kind, info.name, info.version, info.path.string()});
    } catch (const plugin::PluginError& e) {
      throw config::ConfigError(here, "solver.plugin", e.what());
    }
    setup.config.set("solver", section, here);
  }

  std::shared_ptr<State> state_;
};

// `belay replay`: every constraint of a result re-evaluated from its own config. `name` names the
// result in messages.
std::string replay(const std::string& text, const std::string& name, double tol,
                   const std::vector<std::string>& plugin_dirs) {
  const json result = run::parse_result(text, name);
  py::gil_scoped_release release;
  plugin::Registry registry(search_options(plugin_dirs));
  run::Setup s;
  try {
    s = run::setup_from_result(result, registry);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(name + ": " + e.what());
  }
  auto disc = s.transcription->transcribe(*s.problem, s.integrator);
  auto numbers = [](const json& a) {
    std::vector<double> v;
    for (const auto& x : a)
      v.push_back(x.is_number() ? x.get<double>() : std::numeric_limits<double>::quiet_NaN());
    return v;
  };
  const std::vector<double> z = numbers(result.at("decision_vector"));
  std::vector<double> lg, lx;
  if (result.contains("multipliers")) {
    lg = numbers(result["multipliers"].value("constraints", json::array()));
    lx = numbers(result["multipliers"].value("bounds", json::array()));
  }
  return run::to_json(run::replay(disc->nlp(), z, lg, lx), tol).dump();
}

// `belay plugins`: every usable plugin with its option schema, and the libraries refused.
std::string plugins(const std::vector<std::string>& plugin_dirs) {
  plugin::SearchOptions options = search_options(plugin_dirs);
  options.interfaces = {
      {ocp::Model::plugin_kind, ocp::Model::plugin_interface},
      {ocp::Term::plugin_kind, ocp::Term::plugin_interface},
      {ocp::Integrator::plugin_kind, ocp::Integrator::plugin_interface},
      {ocp::Transcription::plugin_kind, ocp::Transcription::plugin_interface},
      {nlp::Solver::plugin_kind, nlp::Solver::plugin_interface},
  };
  const plugin::Registry registry(options);
  json j{{"plugins", json::array()}, {"problems", json::array()}, {"search_path", json::array()}};
  for (const auto& info : registry.list()) j["plugins"].push_back(plugin::to_json(info));
  for (const auto& p : registry.problems())
    j["problems"].push_back({{"path", p.path.string()},
                             {"reason", p.reason},
                             {"kind", p.kind},
                             {"name", p.name},
                             {"incompatible", p.incompatible}});
  for (const auto& d : registry.search_path()) j["search_path"].push_back(d.string());
  return j.dump();
}

// Raises the exception class `name` of belay.errors with the C++ message (and a ConfigError's
// issues: file, line, column, key, message each).
void raise(const char* name, const std::string& message, py::object issues = py::none()) {
  py::object cls = py::module_::import("belay.errors").attr(name);
  py::object exc = issues.is_none() ? cls(message) : cls(message, issues);
  PyErr_SetObject(cls.ptr(), exc.ptr());
}

}  // namespace

PYBIND11_MODULE(_belay, m) {
  m.doc() =
      "The C++ half of the belay package (see belay/__init__.py); not meant to be used "
      "directly.";

  // The messages of apps/belay/guarded.cpp, as Python exceptions.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const config::ConfigError& e) {
      py::list issues;
      for (const auto& i : e.issues())
        issues.append(
            py::make_tuple(i.location.file, i.location.line, i.location.column, i.key, i.message));
      raise("ConfigError", e.what(), issues);
    } catch (const plugin::PluginError& e) {
      raise("PluginError", e.what());
    } catch (const rbd::Error& e) {
      raise("InvalidInput", e.what());
    } catch (const std::invalid_argument& e) {
      raise("InvalidInput", e.what());
    } catch (const std::out_of_range& e) {
      raise("InvalidInput", e.what());
    } catch (const json::exception& e) {
      raise("InvalidInput", e.what());
    }
  });

  py::class_<Solution, std::shared_ptr<Solution>>(m, "Solution")
      .def("text", [](const Solution& s) { return s.text; })
      .def("save", &Solution::save, py::arg("dir"));

  py::class_<Problem>(m, "Problem")
      .def_static("load", &Problem::load, py::arg("file"), py::arg("overrides"),
                  py::arg("plugin_dirs"))
      .def_static("from_object", &Problem::from_object, py::arg("document"), py::arg("origin"),
                  py::arg("bases"), py::arg("overrides"), py::arg("plugin_dirs"))
      .def("config_yaml", &Problem::config_yaml)
      .def("config_json", &Problem::config_json)
      .def("file", &Problem::file)
      .def("check", &Problem::check)
      .def("solve", &Problem::solve, py::arg("warm_text"), py::arg("warm_name"),
           py::arg("warm_duals"), py::arg("solver"), py::arg("options"), py::arg("time_limit"),
           py::arg("callback"), py::arg("threads"), py::arg("jit"));

  m.def(
      "read_result", [](const std::string& path) { return run::read_result(path).dump(); },
      py::arg("path"));
  m.def("replay", &replay, py::arg("text"), py::arg("name"), py::arg("tol"),
        py::arg("plugin_dirs"));
  m.def("plugins", &plugins, py::arg("plugin_dirs"));

  auto rbd = m.def_submodule("rbd", "models/rbd on numpy arrays");
  belay::python::add_rbd(rbd);
}
