#include "step_block.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

namespace belay::transcriptions::detail {

namespace {

using sym::Function;
using sym::NumericPort;
using sym::Sparsity;

// Where the nonzeros of a derivative of F land in the block's derivative.
struct Scatter {
  std::vector<int> target;     // value index in the block's output, -1: dropped
  std::vector<double> factor;  // multiplies the value
};

struct Data {
  StepBlockSpec s;
  int nx = 0, nu = 0, nw = 0;
  bool quadrature = false;
  std::array<Function, 3> jac;  // dF/dx, dF/du, dF/dh
  std::array<Scatter, 3> jac_scatter;
  Sparsity jac_sp;
  std::vector<int> next_target;  // value index of -1 * dz[next[r]] in the Jacobian
  Function hess;                 // lower triangle of lambda^T d2F / dw2
  Scatter hess_scatter;
  Sparsity hess_sp;
  std::size_t n_work = 0;

  int port_offset(int i) const { return i == 0 ? 0 : i == 1 ? nx : nx + nu; }

  // w = (x, u, h) from the block's inputs (null: zeros).
  void gather(const double* z, const double* p, std::vector<double>& w) const {
    w.assign(nw, 0.0);
    for (int k = 0; k < nw; ++k) {
      const StepSource& src = s.sources[k];
      double v = 0;
      if (src.from == StepSource::From::z && z) v = z[src.index];
      if (src.from == StepSource::From::p && p) v = p[src.index];
      w[k] = src.offset + (src.from == StepSource::From::constant ? 0.0 : src.scale * v);
    }
  }
  void args(const std::vector<double>& w, const double** a) const {
    a[0] = w.data();
    a[1] = w.data() + nx;
    a[2] = w.data() + nw - 1;
  }
  bool from_z(int k) const { return s.sources[k].from == StepSource::From::z; }
};

std::vector<NumericPort> block_inputs(const Data& d) {
  return {{"z", Sparsity::dense(d.s.nz, 1)}, {"p", Sparsity::dense(d.s.np, 1)}};
}

class BlockJacobian final : public sym::NumericFunction {
 public:
  explicit BlockJacobian(std::shared_ptr<const Data> d) : d_(std::move(d)) {}
  std::size_t n_work() const override { return 0; }
  void eval(const double* const* in, double* const* out, double*) const noexcept override {
    if (!out[0]) return;
    const Data& d = *d_;
    std::vector<double> w, v, work(d.n_work + 1);
    d.gather(in[0], in[1], w);
    std::fill(out[0], out[0] + d.jac_sp.nnz(), 0.0);
    const double* a[3];
    d.args(w, a);
    for (int i = 0; i < 3; ++i) {
      const Scatter& sc = d.jac_scatter[i];
      if (std::none_of(sc.target.begin(), sc.target.end(), [](int t) { return t >= 0; })) continue;
      v.assign(d.jac[i].nnz_out(0), 0.0);
      double* o[1] = {v.data()};
      d.jac[i].eval(a, o, work.data());
      for (std::size_t k = 0; k < v.size(); ++k)
        if (sc.target[k] >= 0) out[0][sc.target[k]] += sc.factor[k] * v[k];
    }
    for (int t : d.next_target) out[0][t] -= 1.0;
  }
  Function jacobian(int, int) const override {
    throw std::logic_error("multiple_shooting: the step block's Jacobian has no derivatives");
  }
  bool has_hessian() const override { return false; }
  Function lagrangian_hessian(const std::vector<int>&, int, int) const override {
    throw std::logic_error("multiple_shooting: the step block's Jacobian has no Hessian");
  }

 private:
  std::shared_ptr<const Data> d_;
};

class BlockHessian final : public sym::NumericFunction {
 public:
  explicit BlockHessian(std::shared_ptr<const Data> d) : d_(std::move(d)) {}
  void eval(const double* const* in, double* const* out, double*) const noexcept override {
    if (!out[0]) return;
    const Data& d = *d_;
    std::vector<double> w, v(d.hess.nnz_out(0)), mu(d.nx, 0.0), work(d.n_work + 1);
    d.gather(in[0], in[1], w);
    if (d.quadrature) {
      mu[d.s.row] = in[2] ? *in[2] : 0.0;
    } else if (in[2]) {
      std::copy(in[2], in[2] + d.nx, mu.begin());
    }
    const double* a[4];
    d.args(w, a);
    a[3] = mu.data();
    double* o[1] = {v.data()};
    d.hess.eval(a, o, work.data());
    std::fill(out[0], out[0] + d.hess_sp.nnz(), 0.0);
    for (std::size_t k = 0; k < v.size(); ++k)
      if (d.hess_scatter.target[k] >= 0)
        out[0][d.hess_scatter.target[k]] += d.hess_scatter.factor[k] * v[k];
  }
  Function jacobian(int, int) const override {
    throw std::logic_error("multiple_shooting: the step block's Hessian has no derivatives");
  }
  bool has_hessian() const override { return false; }
  Function lagrangian_hessian(const std::vector<int>&, int, int) const override {
    throw std::logic_error("multiple_shooting: the step block's Hessian has no Hessian");
  }

 private:
  std::shared_ptr<const Data> d_;
};

class Block final : public sym::NumericFunction {
 public:
  explicit Block(std::shared_ptr<const Data> d) : d_(std::move(d)) {}
  void eval(const double* const* in, double* const* out, double*) const noexcept override {
    if (!out[0]) return;
    const Data& d = *d_;
    std::vector<double> w, xf(d.nx), work(d.n_work + 1);
    d.gather(in[0], in[1], w);
    const double* a[3];
    d.args(w, a);
    double* o[1] = {xf.data()};
    d.s.step.eval(a, o, work.data());
    if (d.quadrature) {
      out[0][0] = xf[d.s.row];
      return;
    }
    for (int r = 0; r < d.nx; ++r) out[0][r] = xf[r] - (in[0] ? in[0][d.s.next[r]] : 0.0);
  }
  Function jacobian(int out, int in) const override {
    if (out != 0 || in != 0)
      throw std::invalid_argument(
          "multiple_shooting: the step block is differentiated with respect to z only");
    const Data& d = *d_;
    return Function("jac_step_block", block_inputs(d), {{"jac", d.jac_sp}},
                    std::make_shared<BlockJacobian>(d_));
  }
  bool has_hessian() const override { return d_->s.step.has_hessian(); }
  Function lagrangian_hessian(const std::vector<int>& wrt, int objective,
                              int constraints) const override {
    const Data& d = *d_;
    if (wrt != std::vector<int>{0})
      throw std::invalid_argument(
          "multiple_shooting: the step block's Hessian is with respect to z only");
    std::vector<NumericPort> ports = block_inputs(d);
    if (d.quadrature ? (objective != 0 || constraints >= 0) : (objective >= 0 || constraints != 0))
      throw std::invalid_argument("multiple_shooting: the step block's Lagrangian has one output");
    ports.push_back(d.quadrature ? NumericPort{"sigma", Sparsity::dense(1, 1)}
                                 : NumericPort{"lambda", Sparsity::dense(d.nx, 1)});
    return Function("step_block_hess_lag", std::move(ports), {{"hess_lag", d.hess_sp}},
                    std::make_shared<BlockHessian>(d_));
  }

 private:
  std::shared_ptr<const Data> d_;
};

}  // namespace

Function step_block(const std::string& name, StepBlockSpec spec) {
  auto d = std::make_shared<Data>();
  d->s = std::move(spec);
  const Function& F = d->s.step;
  d->nx = F.nnz_out(0);
  d->nu = F.nnz_in(1);
  d->nw = d->nx + d->nu + 1;
  d->quadrature = d->s.next.empty();
  if (F.n_in() != 3 || F.n_out() != 1 || F.nnz_in(0) != d->nx || F.nnz_in(2) != 1)
    throw std::invalid_argument("multiple_shooting: the step Function '" + F.name() +
                                "' is not F(x, u, h) -> xf");
  if (static_cast<int>(d->s.sources.size()) != d->nw ||
      (d->quadrature ? (d->s.row < 0 || d->s.row >= d->nx)
                     : static_cast<int>(d->s.next.size()) != d->nx))
    throw std::logic_error("multiple_shooting: inconsistent step block (internal error)");
  d->n_work = F.n_work();

  // Jacobian: F's pattern through the map, plus -I on the next state.
  std::vector<int> rows, cols;
  const int out_rows = d->quadrature ? 1 : d->nx;
  std::array<std::vector<int>, 3> jr, jc;
  for (int i = 0; i < 3; ++i) {
    d->jac[i] = F.jacobian(0, i);
    d->n_work = std::max(d->n_work, d->jac[i].n_work());
    jr[i] = d->jac[i].sparsity_out(0).row_of_nz();
    jc[i] = d->jac[i].sparsity_out(0).col_of_nz();
    for (std::size_t k = 0; k < jr[i].size(); ++k) {
      const int wk = d->port_offset(i) + jc[i][k];
      if (!d->from_z(wk) || (d->quadrature && jr[i][k] != d->s.row)) continue;
      rows.push_back(d->quadrature ? 0 : jr[i][k]);
      cols.push_back(d->s.sources[wk].index);
    }
  }
  for (int r = 0; r < static_cast<int>(d->s.next.size()); ++r) {
    rows.push_back(r);
    cols.push_back(d->s.next[r]);
  }
  d->jac_sp = Sparsity::from_triplets(out_rows, d->s.nz, rows, cols);
  for (int i = 0; i < 3; ++i) {
    Scatter& sc = d->jac_scatter[i];
    for (std::size_t k = 0; k < jr[i].size(); ++k) {
      const int wk = d->port_offset(i) + jc[i][k];
      const bool keep = d->from_z(wk) && !(d->quadrature && jr[i][k] != d->s.row);
      sc.target.push_back(
          keep ? d->jac_sp.find(d->quadrature ? 0 : jr[i][k], d->s.sources[wk].index) : -1);
      sc.factor.push_back(keep ? d->s.sources[wk].scale : 0.0);
    }
  }
  for (int r = 0; r < static_cast<int>(d->s.next.size()); ++r)
    d->next_target.push_back(d->jac_sp.find(r, d->s.next[r]));

  // Hessian: H_z = A^T H_w A on the lower triangle; two entries of w fed by one z entry fold
  // onto its diagonal, where an off-diagonal entry counts twice (H_ab and H_ba).
  if (F.has_hessian()) {
    d->hess = F.lagrangian_hessian({0, 1, 2}, -1, 0);
    d->n_work = std::max(d->n_work, d->hess.n_work());
    const std::vector<int> hr = d->hess.sparsity_out(0).row_of_nz(),
                           hc = d->hess.sparsity_out(0).col_of_nz();
    std::vector<int> r2, c2;
    for (std::size_t k = 0; k < hr.size(); ++k) {
      if (!d->from_z(hr[k]) || !d->from_z(hc[k])) continue;
      const int a = d->s.sources[hr[k]].index, b = d->s.sources[hc[k]].index;
      r2.push_back(std::max(a, b));
      c2.push_back(std::min(a, b));
    }
    d->hess_sp = Sparsity::from_triplets(d->s.nz, d->s.nz, r2, c2);
    for (std::size_t k = 0; k < hr.size(); ++k) {
      if (!d->from_z(hr[k]) || !d->from_z(hc[k])) {
        d->hess_scatter.target.push_back(-1);
        d->hess_scatter.factor.push_back(0.0);
        continue;
      }
      const int a = d->s.sources[hr[k]].index, b = d->s.sources[hc[k]].index;
      const double twice = a == b && hr[k] != hc[k] ? 2.0 : 1.0;
      d->hess_scatter.target.push_back(d->hess_sp.find(std::max(a, b), std::min(a, b)));
      d->hess_scatter.factor.push_back(twice * d->s.sources[hr[k]].scale *
                                       d->s.sources[hc[k]].scale);
    }
  }
  const char* out = d->quadrature ? "cost" : "g";
  return Function(name, block_inputs(*d), {{out, Sparsity::dense(out_rows, 1)}},
                  std::make_shared<Block>(d));
}

}  // namespace belay::transcriptions::detail
