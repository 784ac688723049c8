#include "belay/nlp/fingerprint.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace belay::nlp {

namespace {

class Fnv {
 public:
  void add(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) {
      h_ ^= c[i];
      h_ *= 1099511628211ull;
    }
  }
  template <class T>
  void add(const std::vector<T>& v) {
    add(v.data(), v.size() * sizeof(T));
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 1469598103934665603ull;
};

}  // namespace

std::uint64_t fingerprint(Problem& nlp) {
  const int n = nlp.n_var(), m = nlp.n_con();
  const auto un = static_cast<std::size_t>(n), um = static_cast<std::size_t>(m);
  std::vector<double> xl(un), xu(un), gl(um), gu(um), x0(un);
  nlp.bounds(xl, xu, gl, gu);
  nlp.initial_guess(x0);
  Fnv h;
  for (const auto* v : {&xl, &xu, &gl, &gu, &x0}) h.add(*v);
  for (const Pattern* p : {&nlp.jacobian_pattern(), &nlp.hessian_pattern()}) {
    h.add(p->row);
    h.add(p->col);
  }
  std::mt19937 gen(5);
  std::uniform_real_distribution<double> d(-0.01, 0.01);
  std::vector<double> grad(un), g(um), lambda(um),
      jac(static_cast<std::size_t>(nlp.jacobian_pattern().nnz())),
      hess(static_cast<std::size_t>(nlp.hessian_pattern().nnz()));
  for (int point = 0; point < 3; ++point) {
    std::vector<double> x = x0;
    if (point > 0)
      for (std::size_t i = 0; i < un; ++i)
        x[i] = std::clamp(x[i] + d(gen) * (1 + std::abs(x[i])), xl[i], xu[i]);
    for (double& l : lambda) l = 100 * d(gen);
    double f = 0;
    // A failed evaluation leaves its output as it is: still deterministic.
    (void)nlp.eval_f(x, f);
    (void)nlp.eval_grad_f(x, grad);
    (void)nlp.eval_g(x, g);
    (void)nlp.eval_jac_g(x, jac);
    if (nlp.has_hessian()) (void)nlp.eval_hessian(x, 0.7, lambda, hess);
    h.add(&f, sizeof f);
    for (const auto* v : {&grad, &g, &jac, &hess}) h.add(*v);
  }
  return h.value();
}

std::string fingerprint_hex(Problem& problem) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fingerprint(problem)));
  return buf;
}

}  // namespace belay::nlp
