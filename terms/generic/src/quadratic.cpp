#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "belay/ocp/model.hpp"
#include "common.hpp"

namespace belay::terms {

config::Schema Quadratic::schema(Kind kind) {
  using config::Option;
  const bool tracking = kind == Kind::tracking;
  config::Schema s;
  s.add(ocp::placement_option(tracking ? "all" : "intervals"));
  s.add(
      Option::string_vector("variables")
          .doc("Names of states, controls, parameters or dt (or vector bases); or give quantity"));
  s.add(
      Option::string("quantity")
          .doc("A model quantity instead of variables (all its components, e.g. base_quaternion)"));
  if (tracking)
    s.add(Option::any("reference")
              .required()
              .doc("Reference: a number (for all components), a list (one per component) or a list "
                   "of rows, one row "
                   "per node 0..N"));
  s.add(ocp::numbers_option("weight").doc("Weight: a number (default 1) or one per component"));
  s.add(Option::boolean("scale_by_dt")
            .default_value(false)
            .doc("Multiply by the interval's dt (needs controls)"));
  s.add(Option::boolean("running").default_value(false).doc(
      "A running cost integrated over the interval by the transcription (needs controls)"));
  s.add(ocp::family_option(tracking ? "tracking" : "regularization"));
  return s;
}

Quadratic::Quadratic(Kind kind, const config::Options& options)
    : TermBase(kind == Kind::tracking ? "tracking" : "regularization", options) {
  if (options.has("quantity")) {
    if (options.has("variables"))
      options.fail("quantity",
                   "give one of variables, quantity (an overlay removes the other "
                   "with variables: null)");
    quantity_ = options.get<std::string>("quantity");
  } else {
    if (!options.has("variables")) options.fail("variables", "give variables or quantity");
    names_ = options.get<std::vector<std::string>>("variables");
    if (names_.empty()) options.fail("variables", "needs at least one variable");
  }
  weight_ = ocp::numbers_from(options, "weight").value_or(ocp::Numbers{{1.0}, true});
  if (weight_.values.empty()) options.fail("weight", "needs at least one number");
  for (double w : weight_.values)
    if (!std::isfinite(w)) options.fail("weight", "weights must be finite");
  scale_by_dt_ = options.get<bool>("scale_by_dt");
  running_ = options.get<bool>("running");
  if (scale_by_dt_ && running_)
    options.fail(
        "scale_by_dt",
        "a running cost is integrated over the interval already; use one of scale_by_dt, running");
  needs_controls_ = scale_by_dt_ || running_;
  if (kind == Kind::regularization) {
    reference_ = ocp::Numbers{{0.0}, true};
    return;
  }
  const config::Options::Entry& e = options.entry("reference");
  const auto* node = std::get_if<config::Node>(&e.value);
  if (node && node->is_sequence() && !node->items().empty() &&
      node->items().front().is_sequence()) {
    per_node_ = true;
    const std::string key = options.path("reference");
    for (std::size_t k = 0; k < node->items().size(); ++k) {
      const config::Node& row = node->items()[k];
      const std::string row_key = config::index_key(key, k);
      if (!row.is_sequence())
        throw config::ConfigError(row.location(), row_key,
                                  "expected a row (a list of numbers), got " + row.describe());
      std::vector<double> r;
      for (std::size_t i = 0; i < row.items().size(); ++i) {
        auto d = ocp::parse_number(row.items()[i]);
        if (!d)
          throw config::ConfigError(row.items()[i].location(), config::index_key(row_key, i),
                                    "expected a number, got " + row.items()[i].describe());
        r.push_back(*d);
      }
      if (k > 0 && r.size() != rows_.front().size())
        throw config::ConfigError(row.location(), row_key,
                                  "wrong size: row has " + std::to_string(r.size()) +
                                      " numbers, row 0 has " +
                                      std::to_string(rows_.front().size()));
      if (r.empty()) throw config::ConfigError(row.location(), row_key, "empty row");
      rows_.push_back(std::move(r));
    }
    row_size_ = static_cast<int>(rows_.front().size());
    return;
  }
  reference_ = ocp::numbers_from(options, "reference");
  if (!reference_ || reference_->values.empty())
    options.fail("reference", "expected a number, a list of numbers or a list of rows");
}

void Quadratic::stage_params(int node, std::span<double> values) const {
  if (!per_node_) return;
  if (node < 0 || node >= static_cast<int>(rows_.size()))
    options_.fail("reference", "has " + std::to_string(rows_.size()) + " rows, but node " +
                                   std::to_string(node) + " needs one: give one row per node 0..N");
  const auto& row = rows_[static_cast<std::size_t>(node)];
  if (values.size() != row.size())
    throw std::invalid_argument("tracking: stage_params buffer has " +
                                std::to_string(values.size()) + " entries, expected " +
                                std::to_string(row.size()));
  std::copy(row.begin(), row.end(), values.begin());
}

// The tracked components: the variables' stage values or the quantity's, with their names; false
// if they are not available at this stage (a control, or a quantity of the controls, on the final
// node).
bool Quadratic::components(const ocp::Stage& stage, std::vector<sym::Expr>& values,
                           std::vector<std::string>& names) const {
  if (!quantity_.empty()) {
    const std::vector<std::string> known =
        stage.model ? stage.model->quantities() : std::vector<std::string>{};
    if (std::find(known.begin(), known.end(), quantity_) == known.end()) {
      std::string list;
      for (const auto& q : known) list += (list.empty() ? "" : ", ") + q;
      options_.fail("quantity", "unknown quantity '" + quantity_ + "'; the model has " +
                                    (list.empty() ? std::string("none") : list));
    }
    sym::VectorX v;
    try {
      v = stage.model->quantity(quantity_, stage.x, stage.u);
    } catch (const std::invalid_argument& e) {
      if (!stage.has_controls()) return false;  // it needs the controls: not at the final node
      options_.fail("quantity", e.what());
    }
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      values.push_back(v[i]);
      names.push_back(quantity_ + "[" + std::to_string(i) + "]");
    }
    return true;
  }
  const auto vars = ocp::resolve_variables(names_, stage, options_, "variables");
  for (const auto& v : vars)
    if (!ocp::available(stage, v)) return false;  // a control on the final node: not applied there
  for (const auto& v : vars) {
    values.push_back(ocp::stage_value(stage, v));
    names.push_back(v.name);
  }
  return true;
}

ocp::TermOutput Quadratic::build(const ocp::Stage& stage) const {
  ocp::TermOutput out;
  std::vector<sym::Expr> values;
  std::vector<std::string> names;
  const bool available = components(stage, values, names);
  if (needs_controls_ && !stage.has_controls()) return out;
  if (!available) return out;
  const std::size_t n = values.size();
  std::string what = std::to_string(n) + (n == 1 ? " component" : " components") + ": ";
  for (std::size_t i = 0; i < n; ++i) what += (i ? ", " : "") + names[i];
  const std::vector<double> w = weight_.sized(n, options_, "weight", what);
  std::vector<sym::Expr> ref(n);
  if (per_node_) {
    if (row_size_ != static_cast<int>(n))
      options_.fail("reference", "wrong size: rows have " + std::to_string(row_size_) +
                                     " numbers, expected " + what);
    if (stage.params.size() != row_size_)
      throw std::invalid_argument("tracking: the stage has " + std::to_string(stage.params.size()) +
                                  " stage parameters, expected " + std::to_string(row_size_));
    for (std::size_t i = 0; i < n; ++i) ref[i] = stage.params[static_cast<Eigen::Index>(i)];
  } else {
    const std::vector<double> r = reference_->sized(n, options_, "reference", what);
    for (std::size_t i = 0; i < n; ++i) ref[i] = r[i];
  }
  sym::Expr cost = 0.0;
  for (std::size_t i = 0; i < n; ++i) cost = cost + w[i] * sq(values[i] - ref[i]);
  if (scale_by_dt_) cost = cost * stage.dt;
  if (running_) {
    out.has_running_cost = true;
    out.running_cost = cost;
  } else {
    out.has_cost = true;
    out.cost = cost;
  }
  return out;
}

}  // namespace belay::terms
