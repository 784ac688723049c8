#include "belay/ocp/term.hpp"

#include <algorithm>
#include <stdexcept>

#include "belay/ocp/model.hpp"
#include "split.hpp"

namespace belay::ocp {

std::vector<int> Placement::resolve(int n, const Schedule& schedule) const {
  std::vector<int> nodes;
  switch (where) {
    case Where::all:
      for (int k = 0; k <= n; ++k) nodes.push_back(k);
      break;
    case Where::initial:
      nodes.push_back(0);
      break;
    case Where::final:
      nodes.push_back(n);
      break;
    case Where::intervals:
      for (int k = 0; k < n; ++k) nodes.push_back(k);
      break;
    case Where::range: {
      const int a = first < 0 ? n + 1 + first : first, b = last < 0 ? n + 1 + last : last;
      if (a < 0 || b > n || a > b)
        throw std::invalid_argument("node range [" + std::to_string(first) + ", " +
                                    std::to_string(last) + "] is outside the horizon's nodes 0.." +
                                    std::to_string(n));
      for (int k = a; k <= b; ++k) nodes.push_back(k);
      break;
    }
    case Where::action: {
      // "L,D": the union of the nodes of several actions (a foot is in stance in both).
      const std::vector<std::string> wanted = detail::split(action, ',');
      for (const auto& w : wanted) {
        bool known = false;
        for (const auto& a : schedule.actions()) known |= a == w;
        if (!known) {
          std::string names;
          for (const auto& a : schedule.actions()) names += (names.empty() ? "" : ", ") + a;
          throw std::invalid_argument("unknown action '" + w + "'; the schedule has: " +
                                      (names.empty() ? std::string("(no actions)") : names));
        }
        for (int k : schedule.nodes_of(w, include_final, n)) nodes.push_back(k);
      }
      std::sort(nodes.begin(), nodes.end());
      nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
      if (first_of_run) {
        std::vector<int> firsts;
        for (std::size_t i = 0; i < nodes.size(); ++i)
          if (i == 0 || nodes[i - 1] != nodes[i] - 1) firsts.push_back(nodes[i]);
        nodes = std::move(firsts);
      }
      if (skip_initial && !nodes.empty() && nodes.front() == 0) nodes.erase(nodes.begin());
      break;
    }
  }
  return nodes;
}

std::string Placement::str() const {
  switch (where) {
    case Where::all:
      return "all nodes";
    case Where::initial:
      return "initial node";
    case Where::final:
      return "final node";
    case Where::intervals:
      return "interval nodes";
    case Where::range:
      return "nodes " + std::to_string(first) + ".." + std::to_string(last);
    case Where::action:
      return "action " + action + (first_of_run ? " (first node of each run)" : "") +
             (skip_initial ? " (not node 0)" : "");
  }
  return "?";
}

sym::Expr Stage::variable(std::string_view name) const {
  if (name == "dt") return dt;
  if (states)
    if (int i = states->find(name); i >= 0) return x[i];
  if (controls && u.size() > 0)
    if (int i = controls->find(name); i >= 0) return u[i];
  if (parameters)
    if (int i = parameters->find(name); i >= 0) return p[i];
  std::string known;
  auto add = [&](const VariableSet* s) {
    if (!s) return;
    for (const auto& n : s->names()) known += (known.empty() ? "" : ", ") + n;
  };
  add(states);
  if (u.size() > 0) add(controls);
  add(parameters);
  known += (known.empty() ? "" : ", ") + std::string("dt");
  if (controls && u.size() == 0 && controls->find(name) >= 0)
    throw std::out_of_range("control '" + std::string(name) + "' does not exist at the final node");
  throw std::out_of_range("unknown variable '" + std::string(name) + "'; known: " + known);
}

}  // namespace belay::ocp
