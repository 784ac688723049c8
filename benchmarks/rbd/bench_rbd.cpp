// bench_rbd: time per call of the rigid-body algorithms on the rope-biped (double), then of
// RNEA, CRBA and a frame Jacobian traced into core/sym and compiled to sym::Functions, next to
// the double call they were traced from. Best of several batches (std::chrono::steady_clock);
// prints markdown tables.
// Usage: bench_rbd [urdf] [--jit]   (default: the repository's rope_biped.urdf; --jit also
// times the Functions as native code, which runs the C compiler once per Function)
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <random>
#include <string>

#include "belay/rbd.hpp"
#include "belay/sym.hpp"

using namespace belay::rbd;

namespace {

volatile double g_sink = 0;

double best_ns_per_call(const std::function<double()>& f) {
  // Calibrate a batch to ~2 ms, then keep the best of 15 batches.
  int n = 1;
  for (;;) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < n; ++k) g_sink = g_sink + f();
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (dt > 2e-3 || n > (1 << 24)) break;
    n *= 2;
  }
  double best = 1e300;
  for (int b = 0; b < 15; ++b) {
    const auto t0 = std::chrono::steady_clock::now();
    for (int k = 0; k < n; ++k) g_sink = g_sink + f();
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, dt / n);
  }
  return best * 1e9;
}

}  // namespace

// One algorithm traced into a Function, and the double call it was traced from.
struct Traced {
  const char* name;
  belay::sym::Function f;
  std::function<void(const double*, const double*, const double*, double*)> numeric;
};

// Times f (interpreted, and native when jit) against the double call at (q, v, a); the
// outputs must agree (they are the same arithmetic, up to the folding of constants).
void compare(const Traced& t, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
             const Eigen::VectorXd& a, bool jit) {
  const belay::sym::Function& f = t.f;
  const int nnz = f.nnz_out(0);
  const double* in[3] = {q.data(), v.data(), a.data()};  // eval reads the first n_in()
  std::vector<double> out(nnz), ref(nnz), work(f.n_work());
  double* res[1] = {out.data()};
  f.eval(in, res, work.data());
  t.numeric(q.data(), v.data(), a.data(), ref.data());
  double err = 0;
  for (int k = 0; k < nnz; ++k) err = std::max(err, std::abs(out[k] - ref[k]));
  const double t_num = best_ns_per_call([&] {
    t.numeric(q.data(), v.data(), a.data(), ref.data());
    return ref[0];
  });
  const double t_sym = best_ns_per_call([&] {
    f.eval(in, res, work.data());
    return out[0];
  });
  std::string native = "-";
  if (jit) {
    const belay::sym::Function fn = f.jit();
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.0f", best_ns_per_call([&] {
                    fn.eval(in, res, work.data());
                    return out[0];
                  }));
    native = buf;
  }
  std::printf("| %s | %d | %zu | %.0f | %.0f | %.2f | %s | %.1e |\n", t.name, nnz,
              f.n_instructions(), t_num, t_sym, t_sym / t_num, native.c_str(), err);
}

int main(int argc, char** argv) {
  bool jit = false;
  std::string path = BELAY_ROPE_BIPED_URDF;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--jit") == 0)
      jit = true;
    else
      path = argv[i];
  }
  const Model m = build_model_from_urdf_file(path);
  Data<double> d(m);
  std::mt19937 rng(0);
  const Eigen::VectorXd q = random_configuration(m, rng);
  Eigen::VectorXd v(m.nv()), a(m.nv());
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < m.nv(); ++k) {
    v[k] = u(rng);
    a[k] = u(rng);
  }
  const FrameIndex foot = m.has_frame("left_foot") ? m.frame_id("left_foot") : m.nframes() - 1;
  Matrix6X<double> J(6, m.nv());

  struct Row {
    const char* name;
    std::function<double()> f;
  };
  const Row rows[] = {
      {"forward_kinematics(q)",
       [&] {
         forward_kinematics(m, d, q);
         return d.oMi.back().p[0];
       }},
      {"rnea(q, v, a)", [&] { return rnea(m, d, q, v, a)[0]; }},
      {"nonlinear_effects(q, v)", [&] { return nonlinear_effects(m, d, q, v)[0]; }},
      {"generalized_gravity(q)", [&] { return generalized_gravity(m, d, q)[0]; }},
      {"crba(q)", [&] { return crba(m, d, q)(0, 0); }},
      {"compute_frame_jacobian LOCAL",
       [&] {
         compute_frame_jacobian(m, d, q, foot, ReferenceFrame::Local, J);
         return J(0, 0);
       }},
      {"compute_frame_jacobian LOCAL_WORLD_ALIGNED",
       [&] {
         compute_frame_jacobian(m, d, q, foot, ReferenceFrame::LocalWorldAligned, J);
         return J(0, 0);
       }},
      {"compute_frame_jacobian WORLD",
       [&] {
         compute_frame_jacobian(m, d, q, foot, ReferenceFrame::World, J);
         return J(0, 0);
       }},
      {"compute_joint_jacobians(q)", [&] { return compute_joint_jacobians(m, d, q)(0, 0); }},
      {"center_of_mass(q)", [&] { return center_of_mass(m, d, q)[0]; }},
      {"integrate(q, v)", [&] { return integrate<double>(m, q, v)[0]; }},
  };
  std::printf("bench_rbd: model '%s' (nq %d, nv %d, %zu joints), frame '%s', double\n\n",
              m.name().c_str(), m.nq(), m.nv(), m.njoints() - 1, m.frame(foot).name.c_str());
  std::printf("| algorithm | time per call [ns] |\n|---|---:|\n");
  for (const Row& r : rows) std::printf("| %s | %.0f |\n", r.name, best_ns_per_call(r.f));

  // The same algorithms traced with symbolic q, v, a (the code is the same template).
  namespace sym = belay::sym;
  const auto c0 = std::chrono::steady_clock::now();
  Data<sym::Expr> ds(m);
  const sym::VectorX qs = sym::symbols("q", m.nq()), vs = sym::symbols("v", m.nv()),
                     as = sym::symbols("a", m.nv());
  const Traced traced[] = {
      {"rnea(q, v, a)",
       sym::Function("rnea", {{"q", qs}, {"v", vs}, {"a", as}},
                     {{"tau", sym::VectorX(rnea(m, ds, qs, vs, as))}}),
       [&](const double* qp, const double* vp, const double* ap, double* out) {
         Eigen::Map<Eigen::VectorXd>(out, m.nv()) =
             rnea(m, d, Eigen::Map<const Eigen::VectorXd>(qp, m.nq()),
                  Eigen::Map<const Eigen::VectorXd>(vp, m.nv()),
                  Eigen::Map<const Eigen::VectorXd>(ap, m.nv()));
       }},
      {"crba(q)", sym::Function("crba", {{"q", qs}}, {{"M", sym::MatrixX(crba(m, ds, qs))}}),
       [&](const double* qp, const double*, const double*, double* out) {
         Eigen::Map<Eigen::MatrixXd>(out, m.nv(), m.nv()) =
             crba(m, d, Eigen::Map<const Eigen::VectorXd>(qp, m.nq()));
       }},
      {"compute_frame_jacobian LOCAL_WORLD_ALIGNED",
       sym::Function("frame_jacobian", {{"q", qs}},
                     {{"J", sym::MatrixX(compute_frame_jacobian(
                                m, ds, qs, foot, ReferenceFrame::LocalWorldAligned))}}),
       [&](const double* qp, const double*, const double*, double* out) {
         compute_frame_jacobian(m, d, Eigen::Map<const Eigen::VectorXd>(qp, m.nq()), foot,
                                ReferenceFrame::LocalWorldAligned, J);
         Eigen::Map<Eigen::MatrixXd>(out, 6, m.nv()) = J;
       }},
  };
  const double trace_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - c0).count();
  std::printf(
      "\ntraced into core/sym, compiled to sym::Function (dense outputs, column-major): "
      "%.1f ms for the three\n\n",
      trace_ms);
  std::printf(
      "| algorithm | outputs | instructions | double [ns] | sym::Function [ns] | ratio | native "
      "(jit) [ns] | max abs difference |\n|---|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Traced& t : traced) compare(t, q, v, a, jit);
  return 0;
}
