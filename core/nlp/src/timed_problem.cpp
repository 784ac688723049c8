#include "belay/nlp/timed_problem.hpp"

#include <chrono>

namespace belay::nlp {

namespace {

// Adds the elapsed time (and a failure, unless disarmed) to the counters, also on an exception.
class Timer {
 public:
  explicit Timer(TimedProblem::Counters& c) : c_(c), start_(std::chrono::steady_clock::now()) {}
  ~Timer() {
    c_.eval_time +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (!ok_) ++c_.n_failed;
  }
  Timer(const Timer&) = delete;
  Timer& operator=(const Timer&) = delete;
  bool done(bool ok) {
    ok_ = ok;
    return ok;
  }

 private:
  TimedProblem::Counters& c_;
  std::chrono::steady_clock::time_point start_;
  bool ok_ = false;
};

}  // namespace

void TimedProblem::write_to(Stats& stats) const {
  stats.eval_time = counters_.eval_time;
  stats.n_eval_f = counters_.n_eval_f;
  stats.n_eval_grad_f = counters_.n_eval_grad_f;
  stats.n_eval_g = counters_.n_eval_g;
  stats.n_eval_jac_g = counters_.n_eval_jac_g;
  stats.n_eval_hessian = counters_.n_eval_hessian;
}

bool TimedProblem::eval_f(std::span<const double> x, double& f) {
  ++counters_.n_eval_f;
  Timer t(counters_);
  return t.done(inner_.eval_f(x, f));
}

bool TimedProblem::eval_grad_f(std::span<const double> x, std::span<double> grad) {
  ++counters_.n_eval_grad_f;
  Timer t(counters_);
  return t.done(inner_.eval_grad_f(x, grad));
}

bool TimedProblem::eval_g(std::span<const double> x, std::span<double> g) {
  ++counters_.n_eval_g;
  Timer t(counters_);
  return t.done(inner_.eval_g(x, g));
}

bool TimedProblem::eval_jac_g(std::span<const double> x, std::span<double> values) {
  ++counters_.n_eval_jac_g;
  Timer t(counters_);
  return t.done(inner_.eval_jac_g(x, values));
}

bool TimedProblem::eval_hessian(std::span<const double> x, double sigma,
                                std::span<const double> lambda, std::span<double> values) {
  ++counters_.n_eval_hessian;
  Timer t(counters_);
  return t.done(inner_.eval_hessian(x, sigma, lambda, values));
}

}  // namespace belay::nlp
