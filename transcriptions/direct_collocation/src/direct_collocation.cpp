#include "belay/transcriptions/direct_collocation.hpp"

#include <stdexcept>
#include <string>
#include <utility>

namespace belay::transcriptions {

namespace {

using sym::Expr;
using sym::VectorX;

std::vector<Expr> entries(const VectorX& v) {
  return {v.data(), v.data() + v.size()};
}

// The local times of the inner points: the midpoint, or the interior Radau points.
std::vector<double> inner_points(CollocationMethod method, const RadauScheme& scheme) {
  if (method == CollocationMethod::hermite_simpson) return {0.5};
  std::vector<double> tau;
  for (int j = 1; j < scheme.degree; ++j) tau.push_back(scheme.tau[static_cast<std::size_t>(j)]);
  return tau;
}

// The NLP of one problem: the kit, with the method's defects and quadrature.
class Builder final : public Kit {
 public:
  Builder(const ocp::Problem& problem, CollocationMethod method, RadauScheme scheme)
      : Kit("direct_collocation", problem, inner_points(method, scheme)),
        method_(method),
        scheme_(std::move(scheme)) {}

 protected:
  void add_interval_rows() override {
    if (method_ == CollocationMethod::hermite_simpson)
      hermite_simpson_defects();
    else
      radau_defects();
  }

  RunningCost add_running_cost(const ocp::Term&, const TermSymbols& at, const Expr& L) override {
    const IntervalSymbols s = interval_symbols(at.x, at.u, at.p);
    const Expr q = quadrature(L, s);
    return {nlp().add_block(at.family, s.z(), at.s, &q, VectorX(0)), true};
  }

 private:
  void hermite_simpson_defects() {
    const NodeLayout& L = layout();
    const IntervalSymbols s =
        interval_symbols(sym::symbols("x", L.nx), sym::symbols("u", L.nu), sym::symbols("p", L.np));
    const Expr h = interval_length(s.u, s.p);
    const VectorX& xm = s.inner[0];
    const VectorX f0 = dynamics(s.x, s.u), fm = dynamics(xm, s.u), f1 = dynamics(s.xn, s.u);
    const VectorX simpson = s.xn - s.x - (h / 6.0) * (f0 + 4.0 * fm + f1);
    const VectorX midpoint = xm - 0.5 * (s.x + s.xn) - (h / 8.0) * (f0 - f1);
    const VectorX z = s.z();
    add_interval_instances(nlp().add_block("simpson_defect", z, VectorX(0), nullptr, simpson),
                           L.nx);
    add_interval_instances(nlp().add_block("hermite_midpoint", z, VectorX(0), nullptr, midpoint),
                           L.nx);
  }

  void radau_defects() {
    const NodeLayout& L = layout();
    const IntervalSymbols s =
        interval_symbols(sym::symbols("x", L.nx), sym::symbols("u", L.nu), sym::symbols("p", L.np));
    const Expr h = interval_length(s.u, s.p);
    const auto pts = s.points();
    const int d = scheme_.degree;
    VectorX g(static_cast<Eigen::Index>(d) * L.nx);
    for (int j = 1; j <= d; ++j) {
      VectorX slope = VectorX::Constant(L.nx, Expr(0.0));
      for (int i = 0; i <= d; ++i)
        slope += scheme_.D(j - 1, i) * (*pts[static_cast<std::size_t>(i)]);
      g.segment(static_cast<Eigen::Index>(j - 1) * L.nx, L.nx) =
          slope - h * dynamics(*pts[static_cast<std::size_t>(j)], s.u);
    }
    add_interval_instances(nlp().add_block("radau_collocation", s.z(), VectorX(0), nullptr, g),
                           d * L.nx);
  }

  // The running cost L (traced at the node's x, u) integrated over the interval by the method's
  // quadrature, as an expression of the interval's symbols.
  Expr quadrature(const Expr& L, const IntervalSymbols& s) const {
    const Expr h = interval_length(s.u, s.p);
    const std::vector<Expr> from = entries(s.x);
    auto at = [&](const VectorX& x) { return sym::substitute({L}, from, entries(x))[0]; };
    if (method_ == CollocationMethod::hermite_simpson)
      return (h / 6.0) * (L + 4.0 * at(s.inner[0]) + at(s.xn));
    const auto pts = s.points();
    Expr sum(0.0);
    for (int j = 1; j <= scheme_.degree; ++j)
      sum = sum + scheme_.weights[static_cast<std::size_t>(j) - 1] *
                      at(*pts[static_cast<std::size_t>(j)]);
    return h * sum;
  }

  CollocationMethod method_;
  RadauScheme scheme_;
};

[[noreturn]] void fail(const std::string& why) {
  throw std::invalid_argument("direct_collocation: " + why);
}

}  // namespace

DirectCollocation::DirectCollocation(CollocationMethod method, int degree)
    : method_(method), degree_(degree) {
  if (method == CollocationMethod::radau && (degree < 1 || degree > 5))
    fail("the radau degree must be in 1..5, not " + std::to_string(degree));
}

std::unique_ptr<ocp::Discretization> DirectCollocation::transcribe(
    const ocp::Problem& problem, std::shared_ptr<const ocp::Integrator> /*integrator*/) const {
  RadauScheme scheme;
  if (method_ == CollocationMethod::radau) scheme = radau_scheme(degree_);
  return Builder(problem, method_, std::move(scheme)).build();
}

}  // namespace belay::transcriptions
