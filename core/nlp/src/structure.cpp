#include "belay/nlp/structure.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace belay::nlp {

Bounds Bounds::of(const Problem& problem) {
  Bounds b;
  const auto n = static_cast<std::size_t>(std::max(problem.n_var(), 0));
  const auto m = static_cast<std::size_t>(std::max(problem.n_con(), 0));
  b.x_lb.resize(n);
  b.x_ub.resize(n);
  b.g_lb.resize(m);
  b.g_ub.resize(m);
  problem.bounds(b.x_lb, b.x_ub, b.g_lb, b.g_ub);
  return b;
}

namespace {

class Messages {
 public:
  explicit Messages(int max) : max_(max) {}
  template <class... Args>
  void add(const Args&... args) {
    ++count_;
    if (count_ > max_) return;
    std::ostringstream s;
    (s << ... << args);
    lines_.push_back(s.str());
  }
  std::vector<std::string> take() {
    if (count_ > max_) lines_.push_back("... and " + std::to_string(count_ - max_) + " more");
    return std::move(lines_);
  }

 private:
  int max_;
  int count_ = 0;
  std::vector<std::string> lines_;
};

void check_pattern(Messages& out, const char* what, const Pattern& p, int rows, int cols,
                   bool lower) {
  if (p.rows != rows || p.cols != cols)
    out.add(what, " pattern is ", p.rows, " x ", p.cols, ", expected ", rows, " x ", cols);
  if (p.row.size() != p.col.size()) {
    out.add(what, " pattern has ", p.row.size(), " row indices but ", p.col.size(),
            " column indices");
    return;
  }
  for (std::size_t k = 0; k < p.row.size(); ++k) {
    const int i = p.row[k], j = p.col[k];
    if (i < 0 || i >= rows || j < 0 || j >= cols)
      out.add(what, " entry ", k, " at (", i, ", ", j, ") is outside ", rows, " x ", cols);
    else if (lower && i < j)
      out.add(what, " entry ", k, " at (", i, ", ", j,
              ") is above the diagonal (lower triangle only)");
  }
}

void check_bounds(Messages& out, const char* what, const std::vector<double>& lb,
                  const std::vector<double>& ub) {
  for (std::size_t i = 0; i < lb.size(); ++i) {
    if (std::isnan(lb[i]) || std::isnan(ub[i]))
      out.add(what, " bound ", i, " is NaN");
    else if (lb[i] > ub[i])
      out.add(what, " bounds ", i, ": lower ", lb[i], " > upper ", ub[i]);
  }
}

}  // namespace

std::vector<std::string> structure_problems(const Problem& problem, int max_messages) {
  Messages out(max_messages);
  const int n = problem.n_var(), m = problem.n_con();
  if (n < 0) out.add("n_var() is ", n);
  if (m < 0) out.add("n_con() is ", m);
  if (n < 0 || m < 0) return out.take();
  check_pattern(out, "Jacobian", problem.jacobian_pattern(), m, n, false);
  check_pattern(out, "Hessian", problem.hessian_pattern(), n, n, true);
  const Bounds b = Bounds::of(problem);
  check_bounds(out, "variable", b.x_lb, b.x_ub);
  check_bounds(out, "constraint", b.g_lb, b.g_ub);
  return out.take();
}

void check_structure(const Problem& problem) {
  const auto problems = structure_problems(problem);
  if (problems.empty()) return;
  std::string msg = "malformed NLP:";
  for (const auto& p : problems) msg += "\n  " + p;
  throw std::invalid_argument(msg);
}

}  // namespace belay::nlp
