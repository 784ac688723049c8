#include "belay/transcriptions/trapezoidal.hpp"

namespace belay::transcriptions {

namespace {

using sym::Expr;
using sym::VectorX;

class Builder final : public Kit {
 public:
  explicit Builder(const ocp::Problem& problem) : Kit("trapezoidal", problem, {}) {}

 protected:
  void add_interval_rows() override {
    const NodeLayout& L = layout();
    const IntervalSymbols s =
        interval_symbols(sym::symbols("x", L.nx), sym::symbols("u", L.nu), sym::symbols("p", L.np));
    const Expr h = interval_length(s.u, s.p);
    const VectorX g = s.xn - s.x - (h / 2.0) * (dynamics(s.x, s.u) + dynamics(s.xn, s.u));
    add_interval_instances(nlp().add_block("trapezoidal_defect", s.z(), VectorX(0), nullptr, g),
                           L.nx);
  }

  RunningCost add_running_cost(const ocp::Term&, const TermSymbols& at, const Expr& L) override {
    const IntervalSymbols s = interval_symbols(at.x, at.u, at.p);
    std::vector<Expr> from(at.x.data(), at.x.data() + at.x.size());
    std::vector<Expr> to(s.xn.data(), s.xn.data() + s.xn.size());
    const Expr q = (interval_length(s.u, s.p) / 2.0) * (L + sym::substitute({L}, from, to)[0]);
    return {nlp().add_block(at.family, s.z(), at.s, &q, VectorX(0)), true};
  }
};

}  // namespace

std::unique_ptr<ocp::Discretization> Trapezoidal::transcribe(
    const ocp::Problem& problem, std::shared_ptr<const ocp::Integrator> /*integrator*/) const {
  return Builder(problem).build();
}

}  // namespace belay::transcriptions
