#include "belay/nlp/stage_structure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>

#include "belay/nlp/problem.hpp"

namespace belay::nlp {

std::vector<StageBlocks> StageStructure::make_blocks() const {
  std::vector<StageBlocks> out(static_cast<std::size_t>(n_stages()));
  for (int k = 0; k < n_stages(); ++k) {
    const StageInfo& s = stage(k);
    StageBlocks& b = out[static_cast<std::size_t>(k)];
    const auto nd = static_cast<Eigen::Index>(s.dynamics_rows.size());
    const auto ng = static_cast<Eigen::Index>(s.rows.size());
    b.dynamics = Eigen::VectorXd::Zero(nd);
    b.dynamics_jacobian = Eigen::MatrixXd::Zero(nd, s.nv());
    b.g = Eigen::VectorXd::Zero(ng);
    b.g_jacobian = Eigen::MatrixXd::Zero(ng, s.nv());
    b.gradient = Eigen::VectorXd::Zero(s.nv());
    b.hessian = Eigen::MatrixXd::Zero(s.nv(), s.nv());
  }
  return out;
}

double StageStructureCheck::max_error() const {
  return std::max({cost, gradient, g, jacobian, hessian});
}

namespace {

std::uint64_t key(int r, int c) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(r)) << 32) |
         static_cast<std::uint32_t>(c);
}

// The global variable of column c of stage k's v_k.
int global_of(const StageStructure& ss, int k, int c) {
  const StageInfo& s = ss.stage(k);
  if (c < s.col_u()) return s.x.offset + c;
  if (c < s.col_next()) return s.u.offset + (c - s.col_u());
  if (c < s.col_p()) return ss.stage(k + 1).x.offset + (c - s.col_next());
  return ss.parameters().offset + (c - s.col_p());
}

double max_diff(const std::unordered_map<std::uint64_t, double>& a,
                const std::unordered_map<std::uint64_t, double>& b) {
  double d = 0;
  for (const auto& [k, v] : a) {
    const auto it = b.find(k);
    d = std::max(d, std::abs(v - (it == b.end() ? 0.0 : it->second)));
  }
  for (const auto& [k, v] : b)
    if (!a.contains(k)) d = std::max(d, std::abs(v));
  return d;
}

}  // namespace

StageStructureCheck compare_stage_structure(Problem& problem, std::span<const double> x,
                                            double sigma, std::span<const double> lambda) {
  StageStructure* ss = problem.stage_structure();
  if (!ss)
    throw std::invalid_argument("compare_stage_structure: no stage structure: " +
                                problem.stage_structure_error());
  const int n = problem.n_var(), m = problem.n_con(), K = ss->n_stages();
  StageStructureCheck out;

  // Ownership: every variable once (a stage's x or u, or a parameter), every row once.
  std::vector<int> var_owned(static_cast<std::size_t>(n), 0),
      row_owned(static_cast<std::size_t>(m), 0);
  auto own = [&](std::vector<int>& count, int i, const char* what) {
    if (i < 0 || i >= static_cast<int>(count.size()))
      out.notes.push_back(std::string(what) + " " + std::to_string(i) + " is out of range");
    else
      ++count[static_cast<std::size_t>(i)];
  };
  for (int k = 0; k < K; ++k) {
    const StageInfo& s = ss->stage(k);
    for (int i = s.x.offset; i < s.x.end(); ++i) own(var_owned, i, "variable");
    for (int i = s.u.offset; i < s.u.end(); ++i) own(var_owned, i, "variable");
    for (int r : s.dynamics_rows) own(row_owned, r, "row");
    for (int r : s.rows) own(row_owned, r, "row");
  }
  const Range p = ss->parameters();
  for (int i = p.offset; i < p.end(); ++i) own(var_owned, i, "variable");
  for (int i = 0; i < n; ++i)
    if (var_owned[static_cast<std::size_t>(i)] != 1)
      out.notes.push_back("variable " + std::to_string(i) + " is owned " +
                          std::to_string(var_owned[static_cast<std::size_t>(i)]) + " times");
  for (int i = 0; i < m; ++i)
    if (row_owned[static_cast<std::size_t>(i)] != 1)
      out.notes.push_back("row " + std::to_string(i) + " is owned " +
                          std::to_string(row_owned[static_cast<std::size_t>(i)]) + " times");
  out.partition = out.notes.empty();

  // The stage view.
  std::vector<StageBlocks> blocks = ss->make_blocks();
  const bool values = ss->eval_values(x, blocks), jacobians = ss->eval_jacobians(x, blocks);
  const bool hessians = problem.has_hessian() && ss->eval_hessians(x, sigma, lambda, blocks);
  // The flat view.
  double f = 0;
  std::vector<double> grad(static_cast<std::size_t>(n)), g(static_cast<std::size_t>(m));
  std::vector<double> jac(static_cast<std::size_t>(problem.jacobian_pattern().nnz()));
  std::vector<double> hess(static_cast<std::size_t>(problem.hessian_pattern().nnz()));
  const bool flat = problem.eval_f(x, f) && problem.eval_grad_f(x, grad) && problem.eval_g(x, g) &&
                    problem.eval_jac_g(x, jac);
  const bool flat_hess = problem.has_hessian() && problem.eval_hessian(x, sigma, lambda, hess);
  if (!values || !jacobians || !flat || hessians != flat_hess) {
    out.notes.push_back("an evaluation failed (not finite)");
    out.cost = out.gradient = out.g = out.jacobian = out.hessian = INFINITY;
    return out;
  }

  double cost = 0;
  std::vector<double> grad_b(static_cast<std::size_t>(n), 0.0);
  std::unordered_map<std::uint64_t, double> jac_b, jac_f, hess_b, hess_f;
  for (int k = 0; k < K; ++k) {
    const StageInfo& s = ss->stage(k);
    const StageBlocks& b = blocks[static_cast<std::size_t>(k)];
    cost += b.cost;
    for (int c = 0; c < s.nv(); ++c)
      grad_b[static_cast<std::size_t>(global_of(*ss, k, c))] += b.gradient[c];
    auto rows = [&](const std::vector<int>& list, const Eigen::VectorXd& val,
                    const Eigen::MatrixXd& J) {
      for (std::size_t i = 0; i < list.size(); ++i) {
        out.g = std::max(out.g, std::abs(val[static_cast<Eigen::Index>(i)] -
                                         g[static_cast<std::size_t>(list[i])]));
        for (int c = 0; c < s.nv(); ++c)
          if (const double v = J(static_cast<Eigen::Index>(i), c); v != 0)
            jac_b[key(list[i], global_of(*ss, k, c))] += v;
      }
    };
    rows(s.dynamics_rows, b.dynamics, b.dynamics_jacobian);
    rows(s.rows, b.g, b.g_jacobian);
    if (hessians)
      for (int a = 0; a < s.nv(); ++a)
        for (int c = 0; c < s.nv(); ++c) {
          const int ga = global_of(*ss, k, a), gc = global_of(*ss, k, c);
          if (ga >= gc && b.hessian(a, c) != 0) hess_b[key(ga, gc)] += b.hessian(a, c);
        }
  }
  out.cost = std::abs(cost - f);
  for (int i = 0; i < n; ++i)
    out.gradient = std::max(out.gradient, std::abs(grad_b[static_cast<std::size_t>(i)] -
                                                   grad[static_cast<std::size_t>(i)]));
  const Pattern& J = problem.jacobian_pattern();
  for (int e = 0; e < J.nnz(); ++e)
    jac_f[key(J.row[static_cast<std::size_t>(e)], J.col[static_cast<std::size_t>(e)])] +=
        jac[static_cast<std::size_t>(e)];
  out.jacobian = max_diff(jac_b, jac_f);
  if (hessians) {
    const Pattern& H = problem.hessian_pattern();
    for (int e = 0; e < H.nnz(); ++e)
      hess_f[key(H.row[static_cast<std::size_t>(e)], H.col[static_cast<std::size_t>(e)])] +=
          hess[static_cast<std::size_t>(e)];
    out.hessian = max_diff(hess_b, hess_f);
  }
  return out;
}

}  // namespace belay::nlp
