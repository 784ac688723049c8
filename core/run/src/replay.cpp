#include "belay/run/replay.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "belay/config/json.hpp"
#include "belay/config/load.hpp"

namespace belay::run {

double ReplayReport::max_violation() const {
  double m = bound_violation;
  for (const auto& f : families) m = std::max(m, f.max_violation);
  return m;
}

namespace {
double outside(double v, double lo, double hi) {
  if (!std::isfinite(v)) return std::numeric_limits<double>::infinity();
  return std::max({0.0, lo - v, v - hi});
}
}  // namespace

ReplayReport replay(nlp::StagedProblem& nlp, std::span<const double> z,
                    std::span<const double> lambda_g, std::span<const double> lambda_x) {
  const int n = nlp.n_var(), m = nlp.n_con();
  if (static_cast<int>(z.size()) != n)
    throw std::invalid_argument("the saved decision vector has " + std::to_string(z.size()) +
                                " entries, the rebuilt NLP has " + std::to_string(n) +
                                " variables (was the config or a plugin changed?)");
  std::vector<double> xl(n), xu(n), gl(m), gu(m), g(m);
  nlp.bounds(xl, xu, gl, gu);
  ReplayReport r;
  if (!nlp.eval_f(z, r.objective)) throw std::runtime_error("replay: the objective failed");
  if (!nlp.eval_g(z, g)) throw std::runtime_error("replay: the constraints failed");
  for (const auto& b : nlp.constraint_blocks()) {
    auto it = std::find_if(r.families.begin(), r.families.end(),
                           [&](const FamilyCheck& f) { return f.family == b.name; });
    if (it == r.families.end()) {
      r.families.push_back({b.name, 0, 0.0, -1});
      it = r.families.end() - 1;
    }
    it->rows += b.size;
    for (int i = b.offset; i < b.offset + b.size; ++i) {
      const double v = outside(g[i], gl[i], gu[i]);
      if (v > it->max_violation || (it->worst_row < 0 && v > 0)) {
        it->max_violation = v;
        it->worst_row = i;
      }
    }
  }
  for (const auto& b : nlp.variable_blocks())
    for (int i = b.offset; i < b.offset + b.size; ++i) {
      const double v = outside(z[i], xl[i], xu[i]);
      if (v > r.bound_violation) {
        r.bound_violation = v;
        r.worst_bound = b.name + "[" + std::to_string(i - b.offset) + "]";
      }
    }
  if (!lambda_g.empty() || !lambda_x.empty()) {
    if (static_cast<int>(lambda_g.size()) != m || static_cast<int>(lambda_x.size()) != n)
      throw std::invalid_argument("the saved multipliers have " + std::to_string(lambda_g.size()) +
                                  " and " + std::to_string(lambda_x.size()) +
                                  " entries, the NLP has " + std::to_string(m) +
                                  " constraints and " + std::to_string(n) + " variables");
    std::vector<double> grad(n), jac(nlp.jacobian_pattern().nnz());
    if (!nlp.eval_grad_f(z, grad) || !nlp.eval_jac_g(z, jac))
      throw std::runtime_error("replay: the derivatives failed");
    const nlp::Pattern& p = nlp.jacobian_pattern();
    for (int k = 0; k < p.nnz(); ++k) grad[p.col[k]] += jac[k] * lambda_g[p.row[k]];
    for (int i = 0; i < n; ++i) grad[i] += lambda_x[i];
    for (const auto& b : nlp.variable_blocks())
      for (int i = b.offset; i < b.offset + b.size; ++i)
        if (std::abs(grad[i]) > r.dual_infeasibility) {
          r.dual_infeasibility = std::abs(grad[i]);
          r.worst_dual = b.name + "[" + std::to_string(i - b.offset) + "]";
        }
  }
  return r;
}

Setup setup_from_result(const nlohmann::json& result, plugin::Registry& registry) {
  if (!result.is_object() || !result.contains("format") || result["format"] != "belay-result/1" ||
      !result.contains("config"))
    throw std::invalid_argument(
        "not a belay result (no \"format\": \"belay-result/1\" or no config)");
  const std::string file = result.value("config_file", std::string("result.json"));
  // Prefer the YAML text: it keeps the order of named terms, hence of the rows and multipliers.
  const auto yaml = result.find("config_yaml");
  Setup s = build_setup(yaml != result.end() && yaml->is_string()
                            ? config::parse(yaml->get<std::string>(), file)
                            : config::from_json(result["config"], config::Location{file, 0, 0}),
                        registry);
  s.file = file;
  return s;
}

nlohmann::json to_json(const ReplayReport& report, double tol) {
  nlohmann::json fams = nlohmann::json::array();
  for (const auto& f : report.families)
    fams.push_back({{"family", f.family},
                    {"rows", f.rows},
                    {"max_violation", f.max_violation},
                    {"worst_row", f.worst_row},
                    {"ok", f.max_violation <= tol}});
  return {{"families", fams},
          {"bound_violation", report.bound_violation},
          {"worst_bound", report.worst_bound},
          {"objective", report.objective},
          {"dual_infeasibility", report.dual_infeasibility},
          {"worst_dual", report.worst_dual},
          {"max_violation", report.max_violation()},
          {"tolerance", tol},
          {"ok", report.within(tol)}};
}

}  // namespace belay::run
