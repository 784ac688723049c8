// belay::nlp — a Problem wrapper that counts and times every evaluation (for Stats).
#pragma once

#include "belay/nlp/problem.hpp"
#include "belay/nlp/solver.hpp"

namespace belay::nlp {

// Forwards everything to the wrapped problem (which must outlive it); the eval_* calls are
// counted and their wall time summed, failed ones (returning false or throwing) included.
class TimedProblem final : public Problem {
 public:
  struct Counters {
    double eval_time = 0;  // s
    int n_eval_f = 0, n_eval_grad_f = 0, n_eval_g = 0, n_eval_jac_g = 0, n_eval_hessian = 0;
    int n_failed = 0;  // evaluations that returned false or threw
  };

  explicit TimedProblem(Problem& inner) : inner_(inner) {}

  Problem& inner() const { return inner_; }
  const Counters& counters() const { return counters_; }
  void reset() { counters_ = {}; }
  // Writes eval_time and the n_eval_* counts into stats.
  void write_to(Stats& stats) const;

  int n_var() const override { return inner_.n_var(); }
  int n_con() const override { return inner_.n_con(); }
  void bounds(std::span<double> x_lb, std::span<double> x_ub, std::span<double> g_lb,
              std::span<double> g_ub) const override {
    inner_.bounds(x_lb, x_ub, g_lb, g_ub);
  }
  void initial_guess(std::span<double> x0) const override { inner_.initial_guess(x0); }
  const Pattern& jacobian_pattern() const override { return inner_.jacobian_pattern(); }
  const Pattern& hessian_pattern() const override { return inner_.hessian_pattern(); }
  bool has_hessian() const override { return inner_.has_hessian(); }
  std::vector<Block> variable_blocks() const override { return inner_.variable_blocks(); }
  std::vector<Block> constraint_blocks() const override { return inner_.constraint_blocks(); }
  // Forwarded as it is: evaluations through the stage view are not counted.
  StageStructure* stage_structure() override { return inner_.stage_structure(); }
  int set_threads(int n) override { return inner_.set_threads(n); }
  std::string stage_structure_error() const override { return inner_.stage_structure_error(); }

  bool eval_f(std::span<const double> x, double& f) override;
  bool eval_grad_f(std::span<const double> x, std::span<double> grad) override;
  bool eval_g(std::span<const double> x, std::span<double> g) override;
  bool eval_jac_g(std::span<const double> x, std::span<double> values) override;
  bool eval_hessian(std::span<const double> x, double sigma, std::span<const double> lambda,
                    std::span<double> values) override;

 private:
  Problem& inner_;
  Counters counters_;
};

}  // namespace belay::nlp
