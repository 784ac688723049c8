#include "belay/integrators/cvodes.hpp"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace belay::integrators {

namespace {

using sym::Expr;
using sym::Function;
using sym::NumericPort;
using sym::SparseExpr;
using sym::Sparsity;
using sym::VectorX;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The ODE in scaled time, phi(y, u, h) = h f(y, u), compiled with what the sensitivity systems
// need. w = (y, u, h) has nw = nx + nu + 1 entries.
struct Compiled {
  int nx = 0, nu = 0, nw = 0;
  CvodesOptions options;
  Function phi;   // (y, u, h) -> phi
  Function jac;   // (y, u, h) -> d phi / dy, sparse nx x nx
  Function dir1;  // (y, u, h, a[nw]) -> phi_w a
  // (y, u, h, a[nw]) -> M(a) = d(phi_w a)/dw, sparse nx x nw, so that D2 phi[a, b] = M(a) b
  // (exact Hessian only). One M per first-order direction serves every pair of directions.
  Function hdir;
  std::vector<int> jac_row, jac_col, hdir_row, hdir_col;
  std::size_t n_work = 0;
};

// sum_k M(r, k) v[k] over the nonzeros of M whose column is below col_end.
VectorX product(const SparseExpr& M, const VectorX& v, int col_end) {
  VectorX out = VectorX::Constant(M.rows(), Expr(0.0));
  const std::vector<int> cols = M.sparsity.col_of_nz();
  for (int k = 0; k < M.nnz(); ++k)
    if (cols[k] < col_end) out[M.sparsity.row()[k]] += M.nonzeros[k] * v[cols[k]];
  return out;
}

std::shared_ptr<Compiled> compile(const ocp::Ode& f, int nx, int nu, const CvodesOptions& o) {
  auto c = std::make_shared<Compiled>();
  c->nx = nx;
  c->nu = nu;
  c->nw = nx + nu + 1;
  c->options = o;
  const VectorX y = sym::symbols("y", nx), u = sym::symbols("u", nu);
  const Expr h = Expr::symbol("h");
  const VectorX fy = f(y, u);
  if (fy.size() != nx)
    throw std::invalid_argument("cvodes: the right-hand side has " + std::to_string(fy.size()) +
                                " entries for " + std::to_string(nx) + " states");
  VectorX phi(nx), w(c->nw);
  for (int i = 0; i < nx; ++i) phi[i] = h * fy[i];
  w << y, u, h;
  const SparseExpr Jw = sym::jacobian(SparseExpr(phi), SparseExpr(w));
  const std::vector<sym::Port> base{{"y", y}, {"u", u}, {"h", SparseExpr(h)}};
  auto with = [&](std::vector<sym::Port> extra) {
    std::vector<sym::Port> p = base;
    p.insert(p.end(), extra.begin(), extra.end());
    return p;
  };
  c->phi = Function("cvodes_rhs", base, {{"phi", phi}});
  c->jac = Function("cvodes_jac", base, {{"jac", sym::jacobian(SparseExpr(phi), SparseExpr(y))}});
  c->jac_row = c->jac.sparsity_out(0).row_of_nz();
  c->jac_col = c->jac.sparsity_out(0).col_of_nz();
  const VectorX a = sym::symbols("a", c->nw);
  const VectorX d1 = product(Jw, a, c->nw);
  c->dir1 = Function("cvodes_sens1", with({{"a", a}}), {{"d1", d1}});
  if (o.hessian == CvodesOptions::Hessian::exact) {
    c->hdir = Function("cvodes_sens2", with({{"a", a}}),
                       {{"M", sym::jacobian(SparseExpr(d1), SparseExpr(w))}});
    c->hdir_row = c->hdir.sparsity_out(0).row_of_nz();
    c->hdir_col = c->hdir.sparsity_out(0).col_of_nz();
  }
  for (const Function* fn : {&c->phi, &c->jac, &c->dir1, &c->hdir})
    c->n_work = std::max(c->n_work, fn->n_work());
  return c;
}

bool finite(const double* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

void silent(int, const char*, const char*, char*, void*) {}

// One CVODES instance solving the step with sensitivities of order 0, 1 or 2 at a point
// w = (x, u, h); the last point and its result are kept, so that the Jacobians with respect to
// x, u and h (separate Functions) cost one solve. Callers hold mutex.
class Engine {
 public:
  Engine(std::shared_ptr<const Compiled> c, int order)
      : c_(std::move(c)),
        order_(order),
        n_(c_->nw),
        ns_(order == 0   ? 0
            : order == 1 ? n_
                         : n_ + n_ * (n_ + 1) / 2) {}
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;
  ~Engine() {
    if (yS_) N_VDestroyVectorArray(yS_, ns_);
    if (mem_) CVodeFree(&mem_);
    if (ls_) SUNLinSolFree(ls_);
    if (A_) SUNMatDestroy(A_);
    if (y_) N_VDestroy(y_);
    if (ctx_) SUNContext_Free(&ctx_);
  }

  std::mutex mutex;

  // Solves at (x, u, h) (null: zeros) unless that is the cached point; false on failure.
  bool solve(const double* x, const double* u, const double* h) {
    std::vector<double>& w = w_;
    w.assign(n_, 0.0);
    if (x) std::copy(x, x + c_->nx, w.begin());
    if (u) std::copy(u, u + c_->nu, w.begin() + c_->nx);
    if (h) w[n_ - 1] = *h;
    if (have_last_ && w == last_w_) return last_ok_;
    last_w_ = w;
    have_last_ = true;
    last_ok_ = finite(w.data(), n_) && integrate();
    return last_ok_;
  }

  const double* y() const { return N_VGetArrayPointer(y_); }
  // First-order sensitivity dy/dw_i, i < nw.
  const double* sens(int i) const { return N_VGetArrayPointer(yS_[i]); }
  // Second-order sensitivity d2y/dw_i dw_j.
  const double* sens2(int i, int j) const {
    if (i > j) std::swap(i, j);
    return N_VGetArrayPointer(yS_[pair(i, j)]);
  }

 private:
  int pair(int i, int j) const { return n_ + j * (j + 1) / 2 + i; }  // i <= j

  bool create() {
    const int nx = c_->nx;
    if (SUNContext_Create(nullptr, &ctx_) != 0) return false;
    y_ = N_VNew_Serial(nx, ctx_);
    A_ = SUNDenseMatrix(nx, nx, ctx_);
    if (!y_ || !A_) return false;
    ls_ = SUNLinSol_Dense(y_, A_, ctx_);
    const int lmm = c_->options.method == CvodesOptions::Method::bdf ? CV_BDF : CV_ADAMS;
    mem_ = CVodeCreate(lmm, ctx_);
    if (!ls_ || !mem_) return false;
    N_VConst(0.0, y_);
    if (CVodeInit(mem_, &Engine::rhs, 0.0, y_) != CV_SUCCESS) return false;
    CVodeSetErrHandlerFn(mem_, &silent, nullptr);
    if (CVodeSetUserData(mem_, this) != CV_SUCCESS ||
        CVodeSStolerances(mem_, c_->options.reltol, c_->options.abstol) != CV_SUCCESS ||
        CVodeSetMaxNumSteps(mem_, c_->options.max_steps) != CV_SUCCESS ||
        CVodeSetLinearSolver(mem_, ls_, A_) != CV_SUCCESS ||
        CVodeSetJacFn(mem_, &Engine::jacobian) != CV_SUCCESS)
      return false;
    if (ns_ > 0) {
      yS_ = N_VCloneVectorArray(ns_, y_);
      if (!yS_) return false;
      initial_sensitivities();
      if (CVodeSensInit(mem_, ns_, CV_STAGGERED, &Engine::sensitivity_rhs, yS_) != CV_SUCCESS ||
          CVodeSensEEtolerances(mem_) != CV_SUCCESS ||
          CVodeSetSensErrCon(mem_, SUNTRUE) != CV_SUCCESS)
        return false;
    }
    dirs_.assign(static_cast<std::size_t>(n_) * n_, 0.0);
    if (order_ == 2) m_values_.assign(c_->hdir_row.size() * static_cast<std::size_t>(n_), 0.0);
    jac_values_.assign(c_->jac_row.size(), 0.0);
    work_.assign(std::max<std::size_t>(c_->n_work, 1), 0.0);
    return true;
  }

  void initial_sensitivities() {
    for (int i = 0; i < ns_; ++i) N_VConst(0.0, yS_[i]);
    for (int i = 0; i < c_->nx; ++i) N_VGetArrayPointer(yS_[i])[i] = 1.0;
  }

  bool integrate() {
    if (!created_) {
      created_ = true;
      usable_ = create();
    }
    if (!usable_) return false;
    std::copy(w_.begin(), w_.begin() + c_->nx, N_VGetArrayPointer(y_));
    if (CVodeReInit(mem_, 0.0, y_) != CV_SUCCESS) return false;
    if (ns_ > 0) {
      initial_sensitivities();
      if (CVodeSensReInit(mem_, CV_STAGGERED, yS_) != CV_SUCCESS) return false;
    }
    if (CVodeSetStopTime(mem_, 1.0) != CV_SUCCESS) return false;
    realtype t = 0;
    if (CVode(mem_, 1.0, y_, &t, CV_NORMAL) < 0) return false;
    if (!finite(y(), c_->nx)) return false;
    if (ns_ > 0) {
      if (CVodeGetSens(mem_, &t, yS_) != CV_SUCCESS) return false;
      for (int i = 0; i < ns_; ++i)
        if (!finite(sens(i), c_->nx)) return false;
    }
    return true;
  }

  // The (y, u, h) arguments of the compiled functions at the state yv.
  void args(const double* yv, const double** a) const {
    a[0] = yv;
    a[1] = w_.data() + c_->nx;
    a[2] = w_.data() + n_ - 1;
  }

  static int rhs(realtype, N_Vector y, N_Vector ydot, void* data) {
    auto& e = *static_cast<Engine*>(data);
    const double* a[3];
    e.args(N_VGetArrayPointer(y), a);
    double* out[1] = {N_VGetArrayPointer(ydot)};
    e.c_->phi.eval(a, out, e.work_.data());
    return finite(out[0], e.c_->nx) ? 0 : 1;  // 1: recoverable, CVODES retries a smaller step
  }

  static int jacobian(realtype, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector,
                      N_Vector) {
    auto& e = *static_cast<Engine*>(data);
    const double* a[3];
    e.args(N_VGetArrayPointer(y), a);
    double* out[1] = {e.jac_values_.data()};
    e.c_->jac.eval(a, out, e.work_.data());
    SUNMatZero(J);
    for (std::size_t k = 0; k < e.jac_values_.size(); ++k)
      SM_ELEMENT_D(J, e.c_->jac_row[k], e.c_->jac_col[k]) = e.jac_values_[k];
    return finite(e.jac_values_.data(), static_cast<int>(e.jac_values_.size())) ? 0 : 1;
  }

  // s_i' = phi_w (S_i, e_i); s_ij' = phi_y s_ij + D2 phi[(S_i, e_i), (S_j, e_j)], where e_i is
  // the unit direction of input i among (u, h) (zero for the x inputs).
  static int sensitivity_rhs(int, realtype, N_Vector y, N_Vector, N_Vector* yS, N_Vector* ySdot,
                             void* data, N_Vector, N_Vector) {
    auto& e = *static_cast<Engine*>(data);
    const int n = e.n_, nx = e.c_->nx;
    for (int i = 0; i < n; ++i) {
      double* d = e.dirs_.data() + static_cast<std::size_t>(i) * n;
      std::fill(d, d + n, 0.0);
      std::copy(N_VGetArrayPointer(yS[i]), N_VGetArrayPointer(yS[i]) + nx, d);
      if (i >= nx) d[i] = 1.0;
    }
    const double* a[6];
    e.args(N_VGetArrayPointer(y), a);
    for (int i = 0; i < n; ++i) {
      a[3] = e.dirs_.data() + static_cast<std::size_t>(i) * n;
      double* out[1] = {N_VGetArrayPointer(ySdot[i])};
      e.c_->dir1.eval(a, out, e.work_.data());
    }
    if (e.order_ == 2) {
      const Compiled& c = *e.c_;
      const std::size_t nm = c.hdir_row.size();
      double* jv[1] = {e.jac_values_.data()};
      c.jac.eval(a, jv, e.work_.data());
      for (int i = 0; i < n; ++i) {
        a[3] = e.dirs_.data() + static_cast<std::size_t>(i) * n;
        double* out[1] = {e.m_values_.data() + i * nm};
        c.hdir.eval(a, out, e.work_.data());
      }
      // s_ij' = phi_y s_ij + M(S~_i) S~_j, as sparse products.
      for (int j = 0; j < n; ++j) {
        const double* dj = e.dirs_.data() + static_cast<std::size_t>(j) * n;
        for (int i = 0; i <= j; ++i) {
          const int p = e.pair(i, j);
          const double* sij = N_VGetArrayPointer(yS[p]);
          double* out = N_VGetArrayPointer(ySdot[p]);
          std::fill(out, out + nx, 0.0);
          for (std::size_t k = 0; k < e.jac_values_.size(); ++k)
            out[c.jac_row[k]] += e.jac_values_[k] * sij[c.jac_col[k]];
          const double* M = e.m_values_.data() + i * nm;
          for (std::size_t k = 0; k < nm; ++k) out[c.hdir_row[k]] += M[k] * dj[c.hdir_col[k]];
        }
      }
    }
    for (int i = 0; i < e.ns_; ++i)
      if (!finite(N_VGetArrayPointer(ySdot[i]), nx)) return 1;
    return 0;
  }

  std::shared_ptr<const Compiled> c_;
  int order_, n_, ns_;
  SUNContext ctx_ = nullptr;
  N_Vector y_ = nullptr;
  N_Vector* yS_ = nullptr;
  SUNMatrix A_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  void* mem_ = nullptr;
  bool created_ = false, usable_ = false;
  std::vector<double> w_, last_w_;
  bool have_last_ = false, last_ok_ = false;
  std::vector<double> dirs_, jac_values_, m_values_, work_;
};

// What the step Function and its derivatives share.
struct Shared {
  std::shared_ptr<const Compiled> c;
  std::unique_ptr<Engine> value, first, second;
};

std::vector<NumericPort> step_inputs(const Compiled& c) {
  return {{"x", Sparsity::dense(c.nx, 1)},
          {"u", Sparsity::dense(c.nu, 1)},
          {"h", Sparsity::dense(1, 1)}};
}
int input_size(const Compiled& c, int in) {
  return in == 0 ? c.nx : in == 1 ? c.nu : 1;
}
int input_offset(const Compiled& c, int in) {
  return in == 0 ? 0 : in == 1 ? c.nx : c.nx + c.nu;
}
const char* input_name(int in) {
  return in == 0 ? "x" : in == 1 ? "u" : "h";
}

void fill_nan(double* out, int n) {
  if (out) std::fill(out, out + n, kNaN);
}

// d xf / d (x | u | h), dense nx x size(in), from the first-order sensitivities.
class StepJacobian final : public sym::NumericFunction {
 public:
  StepJacobian(std::shared_ptr<Shared> s, int in) : s_(std::move(s)), in_(in) {}
  void eval(const double* const* in, double* const* out, double*) const noexcept override {
    const Compiled& c = *s_->c;
    const int cols = input_size(c, in_), off = input_offset(c, in_);
    if (!out[0]) return;
    Engine& e = *s_->first;
    std::lock_guard lock(e.mutex);
    if (!e.solve(in[0], in[1], in[2])) return fill_nan(out[0], c.nx * cols);
    for (int j = 0; j < cols; ++j)
      std::copy(e.sens(off + j), e.sens(off + j) + c.nx, out[0] + j * c.nx);
  }
  Function jacobian(int, int) const override {
    throw std::logic_error(
        "cvodes: the Jacobian of the step is not differentiated further; second derivatives "
        "are the step's lagrangian_hessian");
  }
  bool has_hessian() const override { return false; }
  Function lagrangian_hessian(const std::vector<int>&, int, int) const override {
    throw std::logic_error("cvodes: no Hessian of the step's Jacobian");
  }

 private:
  std::shared_ptr<Shared> s_;
  int in_;
};

// Lower triangle of mu^T d2 xf / dv2, v the concatenation of the inputs in wrt and
// mu = sigma e_0 (objective) + lambda (constraints), from the second-order sensitivities.
class StepHessian final : public sym::NumericFunction {
 public:
  StepHessian(std::shared_ptr<Shared> s, std::vector<int> wrt, bool sigma, bool lambda)
      : s_(std::move(s)), sigma_(sigma), lambda_(lambda) {
    const Compiled& c = *s_->c;
    for (int in : wrt)
      for (int k = 0; k < input_size(c, in); ++k) map_.push_back(input_offset(c, in) + k);
  }
  void eval(const double* const* in, double* const* out, double*) const noexcept override {
    const Compiled& c = *s_->c;
    const int m = static_cast<int>(map_.size());
    if (!out[0]) return;
    std::vector<double> mu(c.nx, 0.0);
    int k = 3;  // the multipliers follow x, u, h
    if (sigma_) {
      if (in[k]) mu[0] += *in[k];
      ++k;
    }
    if (lambda_ && in[k])
      for (int r = 0; r < c.nx; ++r) mu[r] += in[k][r];
    Engine& e = *s_->second;
    std::lock_guard lock(e.mutex);
    if (!e.solve(in[0], in[1], in[2])) return fill_nan(out[0], m * (m + 1) / 2);
    double* v = out[0];
    for (int col = 0; col < m; ++col)
      for (int row = col; row < m; ++row) {
        const double* s = e.sens2(map_[row], map_[col]);
        double sum = 0;
        for (int r = 0; r < c.nx; ++r) sum += mu[r] * s[r];
        *v++ = sum;
      }
  }
  Function jacobian(int, int) const override {
    throw std::logic_error("cvodes: the step's Hessian is not differentiated further");
  }
  bool has_hessian() const override { return false; }
  Function lagrangian_hessian(const std::vector<int>&, int, int) const override {
    throw std::logic_error("cvodes: no Hessian of the step's Hessian");
  }

 private:
  std::shared_ptr<Shared> s_;
  bool sigma_, lambda_;
  std::vector<int> map_;  // position in the concatenated wrt inputs -> index in w
};

// xf = F(x, u, h).
class Step final : public sym::NumericFunction {
 public:
  explicit Step(std::shared_ptr<Shared> s) : s_(std::move(s)) {}
  void eval(const double* const* in, double* const* out, double*) const noexcept override {
    const Compiled& c = *s_->c;
    if (!out[0]) return;
    Engine& e = *s_->value;
    std::lock_guard lock(e.mutex);
    if (!e.solve(in[0], in[1], in[2])) return fill_nan(out[0], c.nx);
    std::copy(e.y(), e.y() + c.nx, out[0]);
  }
  Function jacobian(int out, int in) const override {
    const Compiled& c = *s_->c;
    if (out != 0 || in < 0 || in > 2)
      throw std::out_of_range("cvodes: the step has one output and three inputs");
    const std::string tag = std::string("xf_") + input_name(in);
    return Function("jac_step_" + tag, step_inputs(c),
                    {{"jac_" + tag, Sparsity::dense(c.nx, input_size(c, in))}},
                    std::make_shared<StepJacobian>(s_, in));
  }
  bool has_hessian() const override { return s_->second != nullptr; }
  Function lagrangian_hessian(const std::vector<int>& wrt, int objective,
                              int constraints) const override {
    const Compiled& c = *s_->c;
    std::vector<int> seen;
    int m = 0;
    for (int in : wrt) {
      if (std::find(seen.begin(), seen.end(), in) != seen.end())
        throw std::invalid_argument("cvodes: step lagrangian_hessian: input repeated in wrt");
      seen.push_back(in);
      m += input_size(c, in);
    }
    if (objective >= 0 && c.nx != 1)
      throw std::invalid_argument(
          "cvodes: step lagrangian_hessian: the objective output xf is "
          "not a scalar");
    std::vector<NumericPort> ports = step_inputs(c);
    if (objective >= 0) ports.push_back({"sigma", Sparsity::dense(1, 1)});
    if (constraints >= 0) ports.push_back({"lambda", Sparsity::dense(c.nx, 1)});
    return Function("step_hess_lag", std::move(ports), {{"hess_lag", Sparsity::lower(m)}},
                    std::make_shared<StepHessian>(s_, wrt, objective >= 0, constraints >= 0));
  }

 private:
  std::shared_ptr<Shared> s_;
};

}  // namespace

Cvodes::Cvodes(CvodesOptions options) : options_(options) {
  if (!(options_.reltol >= 0) || !(options_.abstol >= 0) ||
      (options_.reltol == 0 && options_.abstol == 0))
    throw std::invalid_argument("cvodes: reltol and abstol must be >= 0 and not both 0");
  if (options_.max_steps < 1) throw std::invalid_argument("cvodes: max_steps must be >= 1");
}

sym::VectorX Cvodes::step(const ocp::Ode&, const sym::VectorX&, const sym::VectorX&,
                          const sym::Expr&) const {
  throw std::logic_error(
      "cvodes: a numeric integrator has no symbolic step; use step_function() (multiple "
      "shooting does)");
}

sym::Function Cvodes::step_function(const ocp::Ode& f, int nx, int nu) const {
  if (!f) throw std::invalid_argument("cvodes: no right-hand side");
  if (nx < 1 || nu < 0)
    throw std::invalid_argument("cvodes: needs nx >= 1 and nu >= 0, got nx = " +
                                std::to_string(nx) + ", nu = " + std::to_string(nu));
  auto s = std::make_shared<Shared>();
  s->c = compile(f, nx, nu, options_);
  s->value = std::make_unique<Engine>(s->c, 0);
  s->first = std::make_unique<Engine>(s->c, 1);
  if (options_.hessian == CvodesOptions::Hessian::exact)
    s->second = std::make_unique<Engine>(s->c, 2);
  return Function("step", step_inputs(*s->c), {{"xf", Sparsity::dense(nx, 1)}},
                  std::make_shared<Step>(s));
}

}  // namespace belay::integrators
