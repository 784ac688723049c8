#include "belay/run/result.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "belay/config/json.hpp"
#include "belay/config/load.hpp"
#include "belay/nlp/stage_structure.hpp"
#include "belay/run/environment.hpp"
#include "belay/run/phases.hpp"
#include "belay/sym/function.hpp"

namespace belay::run {

namespace {
using nlohmann::json;

json finite_or_null(double v) {
  return std::isfinite(v) ? json(v) : json(nullptr);
}

json vec(std::span<const double> v) {
  json a = json::array();
  for (double d : v) a.push_back(finite_or_null(d));
  return a;
}

void write_csv(const std::filesystem::path& file, const std::vector<double>& time,
               const std::vector<std::string>& names, const Eigen::MatrixXd& m) {
  std::ofstream os(file);
  if (!os) throw std::runtime_error("cannot write " + file.string());
  os << std::setprecision(17) << "time";
  for (const auto& n : names) os << ',' << n;
  os << '\n';
  for (Eigen::Index k = 0; k < m.cols(); ++k) {
    os << time[static_cast<std::size_t>(k)];
    for (Eigen::Index i = 0; i < m.rows(); ++i) os << ',' << m(i, k);
    os << '\n';
  }
  if (!os) throw std::runtime_error("error while writing " + file.string());
}
// The model's quantities at every node (null where one needs the controls: the final node), so
// that plots and checks need no model. A quantity that cannot be evaluated is left out.
json quantities_json(const ocp::Model& model, const ocp::Trajectories& t) {
  json q = json::object();
  const int nx = model.states().size(), nu = model.controls().size();
  const sym::VectorX xs = sym::symbols("x", nx), us = sym::symbols("u", nu);
  const Eigen::Index nodes = t.x.cols();
  for (const auto& name : model.quantities()) {
    sym::VectorX value;
    try {
      value = model.quantity(name, xs, us);
    } catch (const std::exception&) {
      continue;
    }
    const sym::Function f("q", {{"x", xs}, {"u", us}}, {{"value", value}});
    const bool needs_u = nu > 0 && f.jac_sparsity(0, 1).nnz() > 0;
    json rows = json::array();
    std::vector<double> x(static_cast<std::size_t>(nx)), u(static_cast<std::size_t>(nu), 0.0);
    for (Eigen::Index k = 0; k < nodes; ++k) {
      const bool has_u = k < t.u.cols();
      if (needs_u && !has_u) {
        rows.push_back(nullptr);
        continue;
      }
      for (int i = 0; i < nx; ++i) x[static_cast<std::size_t>(i)] = t.x(i, k);
      for (int i = 0; i < nu; ++i) u[static_cast<std::size_t>(i)] = has_u ? t.u(i, k) : 0.0;
      rows.push_back(vec(f({x, u})[0]));
    }
    q[name] = rows;
  }
  return q;
}

}  // namespace

json stage_summary(nlp::Problem& nlp) {
  const nlp::StageStructure* ss = nlp.stage_structure();
  if (!ss) return {{"available", false}, {"reason", nlp.stage_structure_error()}};
  json j{{"available", true},
         {"stages", ss->n_stages()},
         {"parameters", ss->parameters().size},
         {"dynamics", ss->explicit_dynamics() ? "explicit" : "implicit"}};
  int max_nx = 0, max_nu = 0, max_dyn = 0, max_rows = 0;
  for (int k = 0; k < ss->n_stages(); ++k) {
    const nlp::StageInfo& s = ss->stage(k);
    max_nx = std::max(max_nx, s.x.size);
    max_nu = std::max(max_nu, s.u.size);
    max_dyn = std::max(max_dyn, static_cast<int>(s.dynamics_rows.size()));
    max_rows = std::max(max_rows, static_cast<int>(s.rows.size()));
  }
  j["max_nx"] = max_nx;
  j["max_nu"] = max_nu;
  j["max_dynamics_rows"] = max_dyn;
  j["max_stage_rows"] = max_rows;
  return j;
}

json nlp_summary(nlp::StagedProblem& nlp) {
  json j;
  j["variables"] = nlp.n_var();
  j["constraints"] = nlp.n_con();
  j["jacobian_nonzeros"] = nlp.jacobian_pattern().nnz();
  j["hessian_nonzeros"] = nlp.hessian_pattern().nnz();
  std::vector<double> lb(nlp.n_con()), ub(nlp.n_con()), xl(nlp.n_var()), xu(nlp.n_var());
  nlp.bounds(xl, xu, lb, ub);
  int eq = 0;
  for (int i = 0; i < nlp.n_con(); ++i) eq += lb[i] == ub[i];
  j["equalities"] = eq;
  j["inequalities"] = nlp.n_con() - eq;
  json fams = json::array();
  for (const auto& f : nlp.families())
    fams.push_back({{"family", f.name}, {"rows", f.rows}, {"cost_terms", f.cost_instances}});
  j["families"] = fams;
  j["stages"] = stage_summary(nlp);
  return j;
}

namespace {

// What a viewer draws (ocp/visual.hpp): the model's visual description, null without one, and
// the surfaces of the terms. A model whose description fails (its URDF file gone since the solve)
// gets null and the reason, rather than costing the result.
json visual_json(const ocp::Problem& problem) {
  json v = {{"model", nullptr}, {"surfaces", json::array()}};
  try {
    if (const auto model = problem.model().visual()) v["model"] = ocp::to_json(*model);
  } catch (const std::exception& e) {
    v["model_error"] = e.what();
  }
  for (const auto& term : problem.terms())
    if (const auto surface = term->surface()) v["surfaces"].push_back(ocp::to_json(*surface));
  return v;
}

// Node times, states, controls and parameters by name.
void trajectories_json(const ocp::Trajectories& t, json& j) {
  j["time"] = t.time;
  json states = json::object(), controls = json::object(), params = json::object();
  for (std::size_t i = 0; i < t.state_names.size(); ++i) {
    Eigen::VectorXd row = t.x.row(static_cast<Eigen::Index>(i));
    states[t.state_names[i]] =
        vec(std::span<const double>(row.data(), static_cast<std::size_t>(row.size())));
  }
  for (std::size_t i = 0; i < t.control_names.size(); ++i) {
    Eigen::VectorXd row = t.u.row(static_cast<Eigen::Index>(i));
    controls[t.control_names[i]] =
        vec(std::span<const double>(row.data(), static_cast<std::size_t>(row.size())));
  }
  for (std::size_t i = 0; i < t.parameter_names.size(); ++i)
    params[t.parameter_names[i]] = finite_or_null(t.p[static_cast<Eigen::Index>(i)]);
  j["states"] = states;
  j["controls"] = controls;
  j["parameters"] = params;
}

json schedule_json(const ocp::Problem& problem) {
  json spans = json::array();
  for (const auto& sp : problem.schedule().spans())
    spans.push_back({{"action", sp.action},
                     {"first_interval", sp.first_interval},
                     {"intervals", sp.n_intervals}});
  return spans;
}

}  // namespace

json result_json(const Setup& setup, ocp::Discretization& disc, const nlp::Result& result,
                 const SolveInfo& info) {
  json j;
  j["format"] = "belay-result/1";
  j["config"] = config::to_json(setup.config);
  // JSON objects do not keep key order, and the order of named terms fixes the order of the
  // constraint rows (and so of the multipliers): the YAML text keeps it for a replay.
  j["config_yaml"] = config::to_yaml(setup.config);
  j["config_file"] = setup.file.string();
  json plugins = json::array();
  for (const auto& p : setup.plugins)
    plugins.push_back({{"role", p.role},
                       {"kind", p.kind},
                       {"name", p.name},
                       {"version", p.version},
                       {"path", p.path}});
  j["plugins"] = plugins;

  const nlp::Stats& st = result.stats;
  j["status"] = st.status;
  j["success"] = st.success;
  if (!info.stopped.empty()) {
    j["status"] = info.stopped;
    j["solver_status"] = st.status;
    j["success"] = false;
  }
  j["environment"] = environment_json();
  j["acceptable"] = st.acceptable;
  j["stats"] = {{"iterations", st.iterations},
                {"objective", finite_or_null(st.objective)},
                {"constraint_violation", finite_or_null(st.constraint_violation)},
                {"dual_infeasibility", finite_or_null(st.dual_infeasibility)},
                {"wall_time", st.wall_time},
                {"eval_time", st.eval_time},
                {"n_eval_f", st.n_eval_f},
                {"n_eval_grad_f", st.n_eval_grad_f},
                {"n_eval_g", st.n_eval_g},
                {"n_eval_jac_g", st.n_eval_jac_g},
                {"n_eval_hessian", st.n_eval_hessian}};
  if (info.setup_time) j["stats"]["setup_time"] = *info.setup_time;
  if (!info.warm_start.empty())
    j["warm_start"] = {{"file", info.warm_start}, {"duals", info.warm_duals}};
  if (!info.guess_from.empty()) j["guess_from"] = {{"file", info.guess_from}};
  if (!info.continuation.is_null()) j["continuation"] = info.continuation;
  if (!info.guess_fit.is_null()) j["guess_fit"] = info.guess_fit;
  j["nlp"] = nlp_summary(disc.nlp());

  const ocp::Trajectories t = disc.trajectories(result.solution.x);
  trajectories_json(t, j);
  if (setup.problem) {
    j["quantities"] = quantities_json(setup.problem->model(), t);
    j["visual"] = visual_json(*setup.problem);
    if (!setup.problem->schedule().empty()) j["schedule"] = schedule_json(*setup.problem);
  } else {
    j["quantities"] = json::object();
    j["visual"] = {{"model", nullptr}, {"surfaces", json::array()}};
  }
  // A phased problem: one block per phase, its time shifted to its start (run/phases.hpp).
  if (const auto* phased = dynamic_cast<const PhasedDiscretization*>(&disc)) {
    const std::vector<ocp::Trajectories> parts = phased->phase_trajectories(result.solution.x);
    json phases = json::array();
    for (std::size_t k = 0; k < parts.size(); ++k) {
      const PhaseSetup& ph = setup.phased->phases[k];
      const auto& part = phased->parts()[k];
      json b = {{"name", ph.name},
                {"first_variable", part.var_offset},
                {"variables", part.n_var},
                {"first_row", part.row_offset},
                {"rows", part.n_con}};
      trajectories_json(parts[k], b);
      b["quantities"] = quantities_json(ph.setup.problem->model(), parts[k]);
      b["visual"] = visual_json(*ph.setup.problem);
      if (!ph.setup.problem->schedule().empty()) b["schedule"] = schedule_json(*ph.setup.problem);
      phases.push_back(b);
    }
    j["phases"] = phases;
    j["linkage"] = {{"first_row", phased->linkage_row_offset()}, {"rows", phased->linkage_rows()}};
  }
  j["multipliers"] = {{"constraints", vec(result.solution.lam_g)},
                      {"bounds", vec(result.solution.lam_x)}};
  j["decision_vector"] = vec(result.solution.x);
  return j;
}

void write_result(const std::filesystem::path& dir, const Setup& setup, ocp::Discretization& disc,
                  const nlp::Result& result, const SolveInfo& info) {
  std::filesystem::create_directories(dir);
  const json j = result_json(setup, disc, result, info);
  {
    std::ofstream os(dir / "result.json");
    if (!os) throw std::runtime_error("cannot write " + (dir / "result.json").string());
    os << j.dump(1) << '\n';
  }
  const ocp::Trajectories t = disc.trajectories(result.solution.x);
  write_csv(dir / "states.csv", t.time, t.state_names, t.x);
  std::vector<double> tu(t.time.begin(), t.time.end() - (t.time.empty() ? 0 : 1));
  write_csv(dir / "controls.csv", tu, t.control_names, t.u);
  if (const auto* phased = dynamic_cast<const PhasedDiscretization*>(&disc)) {
    const std::vector<ocp::Trajectories> parts = phased->phase_trajectories(result.solution.x);
    for (std::size_t k = 0; k < parts.size(); ++k) {
      const ocp::Trajectories& p = parts[k];
      const std::string name = phased->parts()[k].name;
      write_csv(dir / ("states_" + name + ".csv"), p.time, p.state_names, p.x);
      std::vector<double> pu(p.time.begin(), p.time.end() - (p.time.empty() ? 0 : 1));
      write_csv(dir / ("controls_" + name + ".csv"), pu, p.control_names, p.u);
    }
  }
}

nlp::Point warm_start_from(const nlohmann::json& result, const nlp::Problem& problem, bool duals) {
  auto numbers = [](const nlohmann::json& doc, const char* key, const char* what) {
    if (!doc.is_object() || !doc.contains(key) || !doc[key].is_array())
      throw std::invalid_argument(std::string("the result has no ") + what);
    std::vector<double> v;
    v.reserve(doc[key].size());
    for (const auto& x : doc[key]) {
      if (!x.is_number())
        throw std::invalid_argument(std::string("the result's ") + what + " has a non-number at [" +
                                    std::to_string(v.size()) + "]");
      v.push_back(x.get<double>());
    }
    return v;
  };
  auto expect = [](const std::vector<double>& v, int n, const char* what, const char* of) {
    if (static_cast<int>(v.size()) != n)
      throw std::invalid_argument(std::string("the result has ") + std::to_string(v.size()) + " " +
                                  what + ", the problem " + std::to_string(n) + " " + of +
                                  ": not the same model, horizon and schedule");
  };
  nlp::Point w;
  w.x = numbers(result, "decision_vector", "decision_vector");
  expect(w.x, problem.n_var(), "variables", "variables");
  if (duals) {
    const nlohmann::json m = result.value("multipliers", nlohmann::json());
    w.lam_g = numbers(m, "constraints", "multipliers.constraints");
    w.lam_x = numbers(m, "bounds", "multipliers.bounds");
    expect(w.lam_g, problem.n_con(), "constraint multipliers", "constraints");
    expect(w.lam_x, problem.n_var(), "bound multipliers", "variables");
  }
  return w;
}

ocp::Guess guess_from_result(const nlohmann::json& result, const ocp::Problem& problem) {
  auto numbers = [](const json& v, const std::string& what) {
    if (!v.is_array()) throw std::invalid_argument("the result's " + what + " is not a list");
    std::vector<double> out;
    out.reserve(v.size());
    for (const auto& x : v) {
      if (!x.is_number())
        throw std::invalid_argument("the result's " + what + " has a non-number at [" +
                                    std::to_string(out.size()) + "]");
      out.push_back(x.get<double>());
    }
    return out;
  };
  if (!result.is_object() || !result.contains("time") || !result.contains("states") ||
      !result.contains("controls"))
    throw std::invalid_argument("the result has no time, states and controls (a phased result?)");
  const std::vector<double> time = numbers(result["time"], "time");
  const int nr = static_cast<int>(time.size()) - 1;
  if (nr < 1) throw std::invalid_argument("the result has fewer than two nodes");
  const ocp::Horizon& h = problem.horizon();
  const int n = h.intervals;

  // Spans (first interval, intervals) of the problem and of the result, paired in order.
  std::vector<std::pair<int, int>> mine, theirs;
  const auto& spans = problem.schedule().spans();
  if (spans.empty()) {
    mine.emplace_back(0, n);
    theirs.emplace_back(0, nr);
  } else {
    const json saved = result.value("schedule", json::array());
    if (!saved.is_array() || saved.size() != spans.size())
      throw std::invalid_argument("the result's schedule has " +
                                  std::to_string(saved.is_array() ? saved.size() : 0) +
                                  " spans, the problem's " + std::to_string(spans.size()));
    int covered = 0;
    for (std::size_t i = 0; i < spans.size(); ++i) {
      const json& sp = saved[i];
      const std::string action = sp.value("action", std::string());
      if (action != spans[i].action)
        throw std::invalid_argument("schedule span " + std::to_string(i) + " is '" +
                                    spans[i].action + "', the result's '" + action + "'");
      const int first = sp.value("first_interval", -1), len = sp.value("intervals", 0);
      if (first != covered || len < 1)
        throw std::invalid_argument("the result's schedule span " + std::to_string(i) +
                                    " does not follow the one before it");
      covered += len;
      mine.emplace_back(spans[i].first_interval, spans[i].n_intervals);
      theirs.emplace_back(first, len);
    }
    if (covered != nr)
      throw std::invalid_argument("the result's schedule covers " + std::to_string(covered) +
                                  " intervals, its time " + std::to_string(nr));
  }
  // The result's fractional node for each of the problem's nodes.
  std::vector<double> c(static_cast<std::size_t>(n) + 1);
  for (std::size_t s = 0; s < mine.size(); ++s)
    for (int j = 0; j <= mine[s].second; ++j)
      c[static_cast<std::size_t>(mine[s].first + j)] =
          theirs[s].first + static_cast<double>(j) * theirs[s].second / mine[s].second;
  auto at = [nr](const std::vector<double>& v, double ci) {
    const int i = std::clamp(static_cast<int>(std::floor(ci)), 0, nr - 1);
    const double a = ci - i;
    return (1 - a) * v[static_cast<std::size_t>(i)] + a * v[static_cast<std::size_t>(i) + 1];
  };
  auto series = [&](const char* kind, const std::string& name, int size) {
    const json& group = result[kind];
    if (!group.is_object() || !group.contains(name))
      throw std::invalid_argument(std::string("the result has no ") +
                                  (kind[0] == 's' ? "state" : "control") + " '" + name + "'");
    std::vector<double> v = numbers(group[name], std::string(kind) + " '" + name + "'");
    if (static_cast<int>(v.size()) != size)
      throw std::invalid_argument("the result's " + std::string(kind) + " '" + name + "' has " +
                                  std::to_string(v.size()) + " entries, its time " +
                                  std::to_string(size));
    return v;
  };

  ocp::Guess g;
  const auto& xs = problem.states();
  g.x.assign(static_cast<std::size_t>(n) + 1, std::vector<double>(xs.size()));
  for (int i = 0; i < xs.size(); ++i) {
    const std::vector<double> v = series("states", xs[i].name, nr + 1);
    for (int k = 0; k <= n; ++k)
      g.x[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] =
          at(v, c[static_cast<std::size_t>(k)]);
  }
  const auto& us = problem.controls();
  if (us.size() > 0) {
    g.u.assign(static_cast<std::size_t>(n), std::vector<double>(us.size()));
    for (int i = 0; i < us.size(); ++i) {
      const std::vector<double> v = series("controls", us[i].name, nr);
      for (int k = 0; k < n; ++k) {
        const double mid =
            0.5 * (c[static_cast<std::size_t>(k)] + c[static_cast<std::size_t>(k) + 1]);
        const int ri = std::clamp(static_cast<int>(std::floor(mid)), 0, nr - 1);
        g.u[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)] =
            v[static_cast<std::size_t>(ri)];
      }
    }
  }
  if (h.mode == ocp::TimeMode::per_interval) {
    g.dt.resize(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k)
      g.dt[static_cast<std::size_t>(k)] =
          at(time, c[static_cast<std::size_t>(k) + 1]) - at(time, c[static_cast<std::size_t>(k)]);
  }
  return g;
}

std::vector<std::string> coarse_overrides(const ocp::Problem& problem, double factor) {
  if (!(factor > 0 && factor < 1))
    throw std::invalid_argument("the coarsening factor must be in (0, 1), got " +
                                std::to_string(factor));
  const ocp::Horizon& h = problem.horizon();
  auto coarse = [factor](int n) { return std::max(1, static_cast<int>(std::lround(n * factor))); };
  std::vector<std::string> sets;
  int nc = 0;
  const auto& spans = problem.schedule().spans();
  if (spans.empty()) {
    nc = coarse(h.intervals);
  } else {
    std::string list = "schedule=[";
    for (std::size_t i = 0; i < spans.size(); ++i) {
      const int n = coarse(spans[i].n_intervals);
      nc += n;
      list += (i ? ", " : "") + std::string("{action: ") + spans[i].action +
              ", intervals: " + std::to_string(n) + "}";
    }
    sets.push_back(list + "]");
  }
  if (nc >= h.intervals)
    throw std::invalid_argument("a coarsening factor of " + std::to_string(factor) + " leaves " +
                                std::to_string(nc) + " of " + std::to_string(h.intervals) +
                                " intervals: not a coarser grid");
  sets.push_back("horizon.intervals=" + std::to_string(nc));
  if (h.mode == ocp::TimeMode::per_interval) {
    const double r = static_cast<double>(h.intervals) / nc;
    std::ostringstream b, g;
    b << std::setprecision(17) << "horizon.dt_bounds=[" << h.dt_min * r << ", " << h.dt_max * r
      << "]";
    g << std::setprecision(17) << "horizon.dt_guess=" << h.dt_guess * r;
    sets.push_back(b.str());
    sets.push_back(g.str());
  }
  return sets;
}

}  // namespace belay::run
