// bench_rope_biped_id: the rope-biped's inverse-dynamics residual of the paper's
// OCP (docs/rope_biped.md §4.2),
//   tau = RNEA(q, v, a) - J_l^T F_l - J_r^T F_r - J_a^T F_rope,
// 58 inputs (q 17, v 16, a 16, three 3-D forces), 16 outputs, traced from
// models/rbd into core/sym. Times per call: the function, its Jacobian with
// respect to all inputs and the Hessian of lambda^T tau (lower triangle), in
// the interpreter and as native code (Function::jit), next to the numeric
// double evaluation (RNEA plus three frame Jacobians). This is the function
// whose CasADi SX timings the project compares against.
// Usage: bench_rope_biped_id [--no-jit]
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <string>

#include "belay/rbd.hpp"
#include "belay/sym.hpp"

using namespace belay;

namespace {

volatile double g_sink = 0;

double best_us(const std::function<void()>& f) {
  int n = 1;
  for (;;) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < n; ++k) f();
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (dt > 5e-3 || n > (1 << 22)) break;
    n *= 2;
  }
  double best = 1e300;
  for (int b = 0; b < 11; ++b) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < n; ++k) f();
    best = std::min(
        best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n);
  }
  return best * 1e6;
}

template <typename S>
Eigen::Matrix<S, Eigen::Dynamic, 1> residual(const rbd::Model& m, rbd::Data<S>& d,
                                             const Eigen::Matrix<S, -1, 1>& x,
                                             const rbd::FrameIndex frames[3]) {
  const int nq = m.nq(), nv = m.nv();
  const Eigen::Matrix<S, -1, 1> q = x.head(nq), v = x.segment(nq, nv), a = x.segment(nq + nv, nv);
  Eigen::Matrix<S, -1, 1> tau = rbd::rnea(m, d, q, v, a);
  rbd::compute_joint_jacobians(m, d, q);
  for (int f = 0; f < 3; ++f) {
    const rbd::Matrix6X<S> J =
        rbd::get_frame_jacobian(m, d, frames[f], rbd::ReferenceFrame::LocalWorldAligned);
    const Eigen::Matrix<S, 3, 1> F = x.segment(nq + 2 * nv + 3 * f, 3);
    tau -= J.topRows(3).transpose() * F;
  }
  return tau;
}

}  // namespace

int main(int argc, char** argv) {
  const bool jit = !(argc > 1 && std::strcmp(argv[1], "--no-jit") == 0);
  const rbd::Model m = rbd::build_model_from_urdf_file(BELAY_ROPE_BIPED_URDF);
  const rbd::FrameIndex frames[3] = {m.frame_id("left_foot"), m.frame_id("right_foot"),
                                     m.frame_id("rope_anchor")};
  const int n_in = m.nq() + 2 * m.nv() + 9;

  // Trace, compile, differentiate.
  auto t0 = std::chrono::steady_clock::now();
  rbd::Data<sym::Expr> ds(m);
  const sym::VectorX x = sym::symbols("x", n_in);
  const sym::VectorX tau = residual<sym::Expr>(m, ds, x, frames);
  sym::Function f("rope_biped_id", {{"x", x}}, {{"tau", tau}});
  auto t1 = std::chrono::steady_clock::now();
  sym::Function J = f.jacobian(0, 0);
  auto t2 = std::chrono::steady_clock::now();
  sym::Function H = f.lagrangian_hessian({0}, -1, 0);
  auto t3 = std::chrono::steady_clock::now();
  auto ms = [](auto a, auto b) { return std::chrono::duration<double, std::milli>(b - a).count(); };

  // A random state with a unit quaternion.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::VectorXd xv(n_in), lam(m.nv());
  for (int i = 0; i < n_in; ++i) xv[i] = u(rng);
  xv.segment(3, 4).normalize();
  for (int i = 0; i < m.nv(); ++i) lam[i] = u(rng);

  rbd::Data<double> dd(m);
  Eigen::VectorXd ref = residual<double>(m, dd, xv, frames);
  std::vector<double> out(std::max(J.nnz_out(0), H.nnz_out(0)) + 16);
  auto ws = H.workspace();
  ws.work.resize(std::max({f.n_work(), J.n_work(), H.n_work()}));
  const double* in1[1] = {xv.data()};
  const double* in2[2] = {xv.data(), lam.data()};
  double* res[1] = {out.data()};
  f.eval(in1, res, ws.work.data());
  double err = 0;
  for (int i = 0; i < m.nv(); ++i) err = std::max(err, std::abs(out[i] - ref[i]));

  const double t_num = best_us([&] { g_sink = residual<double>(m, dd, xv, frames)[0]; });
  const double tf = best_us([&] { f.eval(in1, res, ws.work.data()); });
  const double tj = best_us([&] { J.eval(in1, res, ws.work.data()); });
  const double th = best_us([&] { H.eval(in2, res, ws.work.data()); });

  std::printf(
      "rope-biped inverse-dynamics residual: %d inputs, %d outputs; max |sym - double| = %.2e\n\n",
      n_in, m.nv(), err);
  std::printf(
      "| evaluation | nonzeros | instructions | interpreter [us] | ratio to f "
      "|\n|---|---:|---:|---:|---:|\n");
  std::printf("| double: RNEA + 3 frame Jacobians | 16 | - | %.3f | - |\n", t_num);
  std::printf("| f = tau | %d | %zu | %.3f | 1.0 |\n", f.nnz_out(0), f.n_instructions(), tf);
  std::printf("| Jacobian dtau/dx | %d | %zu | %.3f | %.1f |\n", J.nnz_out(0), J.n_instructions(),
              tj, tj / tf);
  std::printf("| Hessian of lambda^T tau (lower) | %d | %zu | %.3f | %.1f |\n", H.nnz_out(0),
              H.n_instructions(), th, th / tf);
  std::printf("\nconstruction: trace + compile %.1f ms, Jacobian %.1f ms, Hessian %.1f ms\n",
              ms(t0, t1), ms(t1, t2), ms(t2, t3));
  if (jit) {
    auto c0 = std::chrono::steady_clock::now();
    sym::Function fn = f.jit(), Jn = J.jit(), Hn = H.jit();
    auto c1 = std::chrono::steady_clock::now();
    const double nf = best_us([&] { fn.eval(in1, res, ws.work.data()); });
    const double nj = best_us([&] { Jn.eval(in1, res, ws.work.data()); });
    const double nh = best_us([&] { Hn.eval(in2, res, ws.work.data()); });
    std::printf("\n| native (jit, cc -O1) | time [us] | ratio to native f |\n|---|---:|---:|\n");
    std::printf("| f | %.3f | 1.0 |\n| Jacobian | %.3f | %.1f |\n| Hessian | %.3f | %.1f |\n", nf,
                nj, nj / nf, nh, nh / nf);
    std::printf("\njit: %.1f s (0 when served from the cache)\n",
                std::chrono::duration<double>(c1 - c0).count());
  }
  return 0;
}
