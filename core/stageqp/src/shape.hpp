// Internal: the check that a QP handed to a solver has the shape the solver was made for, and the
// order in which a solution's vectors are walked.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "belay/stageqp/stage_qp.hpp"

namespace belay::stageqp::detail {

// Throws std::invalid_argument naming the solver, the stage and the size that differ. Allocates
// only on that error path.
inline void check_shape(const char* who, const StageQp& qp, const std::vector<StageDims>& dims,
                        int np) {
  if (qp.n_stages() != static_cast<int>(dims.size()) || qp.np() != np)
    throw std::invalid_argument(std::string(who) + ": the QP has " + std::to_string(qp.n_stages()) +
                                " stages and np = " + std::to_string(qp.np()) +
                                ", the solver was made for " + std::to_string(dims.size()) +
                                " stages and np = " + std::to_string(np));
  for (int k = 0; k < qp.n_stages(); ++k) {
    const StageDims& a = qp.dims(k);
    const StageDims& b = dims[static_cast<std::size_t>(k)];
    if (a.nx != b.nx || a.nu != b.nu || a.ng != b.ng)
      throw std::invalid_argument(std::string(who) + ": stage " + std::to_string(k) +
                                  " has (nx, nu, ng) = (" + std::to_string(a.nx) + ", " +
                                  std::to_string(a.nu) + ", " + std::to_string(a.ng) +
                                  "), the solver was made for (" + std::to_string(b.nx) + ", " +
                                  std::to_string(b.nu) + ", " + std::to_string(b.ng) + ")");
    const QpStage& s = qp[k];
    const int nw = a.nx + a.nu + np;
    const int nx1 = k + 1 < qp.n_stages() ? qp.dims(k + 1).nx : 0;
    auto block = [&](const char* name, Eigen::Index r, Eigen::Index c, int wr, int wc) {
      if (r != wr || c != wc)
        throw std::invalid_argument(std::string(who) + ": stage " + std::to_string(k) + ": " +
                                    name + " is " + std::to_string(r) + " x " + std::to_string(c) +
                                    ", should be " + std::to_string(wr) + " x " +
                                    std::to_string(wc));
    };
    block("H", s.H.rows(), s.H.cols(), nw, nw);
    block("h", s.h.rows(), 1, nw, 1);
    block("A", s.A.rows(), s.A.cols(), nx1, a.nx);
    block("B", s.B.rows(), s.B.cols(), nx1, a.nu);
    block("P", s.P.rows(), s.P.cols(), nx1, np);
    block("b", s.b.rows(), 1, nx1, 1);
    block("G", s.G.rows(), s.G.cols(), a.ng, nw);
    block("g", s.g.rows(), 1, a.ng, 1);
  }
}

// Throws std::invalid_argument if `s` is not sized for `qp` (as make_solution() sizes it).
inline void check_solution(const char* who, const StageQp& qp, const QpSolution& s) {
  const auto n = static_cast<std::size_t>(qp.n_stages());
  if (s.x.size() != n || s.u.size() != n || s.nu.size() != n || s.lambda.size() != n - 1)
    throw std::invalid_argument(std::string(who) +
                                ": the solution's stage counts do not match the QP's " +
                                std::to_string(n) + " stages (make it with make_solution)");
  auto size = [&](const char* what, int k, Eigen::Index got, int want) {
    if (got != want)
      throw std::invalid_argument(std::string(who) + ": " + what + "[" + std::to_string(k) +
                                  "] has " + std::to_string(got) + " entries, the QP needs " +
                                  std::to_string(want) + " (make it with make_solution)");
  };
  for (int k = 0; k < qp.n_stages(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    size("x", k, s.x[i].size(), qp.dims(k).nx);
    size("u", k, s.u[i].size(), qp.dims(k).nu);
    size("nu", k, s.nu[i].size(), qp.dims(k).ng);
    if (k + 1 < qp.n_stages()) size("lambda", k, s.lambda[i].size(), qp.dims(k + 1).nx);
  }
  size("p", 0, s.p.size(), qp.np());
}

// f(v) for each of a solution's vectors in the flattened order: x_k, u_k, lambda_k, nu_k per
// stage, then p (GmresRefiner's layout of a solution).
template <class Sol, class F>
void each_solution_vector(Sol& s, F&& f) {
  for (std::size_t k = 0; k < s.x.size(); ++k) {
    f(s.x[k]);
    f(s.u[k]);
    if (k < s.lambda.size()) f(s.lambda[k]);
    f(s.nu[k]);
  }
  f(s.p);
}

}  // namespace belay::stageqp::detail
