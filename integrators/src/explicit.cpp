#include <stdexcept>
#include <string>

#include "belay/integrators/euler.hpp"
#include "belay/integrators/rk4.hpp"

namespace belay::integrators {

namespace {
sym::VectorX eval_rhs(const ocp::Ode& f, const sym::VectorX& x, const sym::VectorX& u,
                      const char* who) {
  sym::VectorX dx = f(x, u);
  if (dx.size() != x.size())
    throw std::invalid_argument(std::string(who) + ": the right-hand side has " +
                                std::to_string(dx.size()) + " entries for " +
                                std::to_string(x.size()) + " states");
  return dx;
}
}  // namespace

SubsteppedIntegrator::SubsteppedIntegrator(int substeps) : substeps_(substeps) {
  if (substeps < 1)
    throw std::invalid_argument("integrator: substeps must be >= 1, got " +
                                std::to_string(substeps));
}

sym::VectorX SubsteppedIntegrator::step(const ocp::Ode& f, const sym::VectorX& x,
                                        const sym::VectorX& u, const sym::Expr& h) const {
  if (!f) throw std::invalid_argument(name() + ": no right-hand side");
  const sym::Expr hs = substeps_ == 1 ? h : h / static_cast<double>(substeps_);
  sym::VectorX xs = x;
  for (int i = 0; i < substeps_; ++i) xs = substep(f, xs, u, hs);
  return xs;
}

sym::VectorX Euler::substep(const ocp::Ode& f, const sym::VectorX& x, const sym::VectorX& u,
                            const sym::Expr& h) const {
  const sym::VectorX k1 = eval_rhs(f, x, u, "euler");
  sym::VectorX out(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) out[i] = x[i] + h * k1[i];
  return out;
}

sym::VectorX Rk4::substep(const ocp::Ode& f, const sym::VectorX& x, const sym::VectorX& u,
                          const sym::Expr& h) const {
  const Eigen::Index n = x.size();
  const sym::Expr h2 = h / 2.0, h6 = h / 6.0;
  auto shifted = [&](const sym::VectorX& k, const sym::Expr& a) {
    sym::VectorX y(n);
    for (Eigen::Index i = 0; i < n; ++i) y[i] = x[i] + a * k[i];
    return y;
  };
  const sym::VectorX k1 = eval_rhs(f, x, u, "rk4");
  const sym::VectorX k2 = eval_rhs(f, shifted(k1, h2), u, "rk4");
  const sym::VectorX k3 = eval_rhs(f, shifted(k2, h2), u, "rk4");
  const sym::VectorX k4 = eval_rhs(f, shifted(k3, h), u, "rk4");
  sym::VectorX out(n);
  for (Eigen::Index i = 0; i < n; ++i)
    out[i] = x[i] + h6 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
  return out;
}

}  // namespace belay::integrators
