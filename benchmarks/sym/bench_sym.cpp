// bench_sym — the cost of core/sym on a problem shaped like floating-base
// inverse dynamics.
//
// Model: a 10-body kinematic tree — a floating base (position + unit
// quaternion) and two chains of revolute joints hanging from it (5 and 4
// joints) with varied axes, placements and inertias. The recursive
// Newton-Euler algorithm is written once as a template on the scalar, with
// Eigen fixed-size 3x3 / 3-vector math and a small templated spatial algebra,
// and instantiated with double (reference) and with sym::Expr (traced).
//
// One input vector x of 58 numbers:
//   q    16 = base position (3) + base quaternion w,x,y,z (4) + 9 joint angles
//   v    15 = base twist in the base frame (angular 3, linear 3) + 9 joint rates
//   a    15 = base spatial acceleration (6) + 9 joint accelerations
//   fext 12 = world-frame force (3) and moment (3) at the tip of each chain
// Output tau: 15 generalized forces (base wrench 6 + 9 joint torques).
//
// Reported: instruction counts and time per call of f, of its Jacobian
// d tau / d x (sparse, 15 x 58) and of the Lagrangian Hessian of lambda^T tau
// w.r.t. x (sparse lower triangle, 58 x 58), their ratios to f, nonzeros, and
// construction times (tracing, compilation, differentiation). The plain double
// instantiation of the template is timed for reference.
//
// Native code (Function::jit, the system C compiler) is timed too, except with
// --quick or --no-jit; compiled objects are cached in the temp directory, so
// only the first run pays for the C compiler.
//
// Usage: bench_sym [--quick] [--jit | --no-jit]
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "belay/sym/function.hpp"

namespace {

namespace sym = belay::sym;

constexpr int kBodies = 10;  // base + 9 links
constexpr int kJoints = 9;
constexpr int kNq = 7 + kJoints;          // 16
constexpr int kNv = 6 + kJoints;          // 15
constexpr int kNf = 12;                   // two 3-D forces and two 3-D moments
constexpr int kNx = kNq + 2 * kNv + kNf;  // 58
constexpr int kTipA = 5, kTipB = 9;       // bodies where the external loads act

// ---------------------------------------------------------------- model data
struct BodyData {
  int parent;               // -1 for the base
  Eigen::Vector3d axis;     // joint axis in the joint frame (unit)
  Eigen::Matrix3d R_place;  // placement of the joint frame in the parent
  Eigen::Vector3d p_place;
  double mass;
  Eigen::Vector3d com;      // in the body frame
  Eigen::Matrix3d inertia;  // about the centre of mass, body frame
};

std::array<BodyData, kBodies> make_model() {
  std::array<BodyData, kBodies> m{};
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int parents[kBodies] = {-1, 0, 1, 2, 3, 4, 0, 6, 7, 8};
  // Varied axes: principal ones and some oblique ones.
  const Eigen::Vector3d axes[kBodies] = {{0, 0, 1},      {0, 0, 1},      {0, 1, 0}, {1, 0, 0},
                                         {0, 1, 1},      {1, 0.2, -0.3}, {1, 0, 0}, {0, 1, 0},
                                         {0.3, -0.5, 1}, {0, 0, 1}};
  for (int i = 0; i < kBodies; ++i) {
    BodyData& b = m[static_cast<std::size_t>(i)];
    b.parent = parents[i];
    b.axis = axes[i].normalized();
    // Most placements have a rotation, a few are pure translations (sparser).
    if (i % 3 == 0) {
      b.R_place.setIdentity();
    } else {
      const Eigen::Vector3d ax = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      b.R_place = Eigen::AngleAxisd(0.7 * u(rng), ax).toRotationMatrix();
    }
    b.p_place = Eigen::Vector3d(0.1 * u(rng), 0.1 * u(rng), 0.3 + 0.1 * u(rng));
    if (i == 6) b.p_place = Eigen::Vector3d(0.0, 0.25, 0.0);  // second chain's hip
    b.mass = (i == 0 ? 8.0 : 1.0 + 0.5 * u(rng));
    b.com = Eigen::Vector3d(0.05 * u(rng), 0.05 * u(rng), 0.15 + 0.05 * u(rng));
    const Eigen::Vector3d d(0.02 + 0.01 * u(rng), 0.02 + 0.01 * u(rng), 0.01 + 0.005 * u(rng));
    Eigen::Matrix3d off;
    off << 0, 1e-3 * u(rng), 1e-3 * u(rng), 0, 0, 1e-3 * u(rng), 0, 0, 0;
    b.inertia = Eigen::Matrix3d(d.asDiagonal()) + off + off.transpose();
  }
  return m;
}

const std::array<BodyData, kBodies>& model() {
  static const auto m = make_model();
  return m;
}

// ---------------------------------------------------------- spatial algebra
template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

template <typename T>
struct Motion {  // angular, linear
  Vec3<T> w, v;
};
template <typename T>
struct Force {  // moment, force
  Vec3<T> n, f;
};

// Pose of a child frame in its parent: x_parent = R x_child + p.
template <typename T>
struct Transform {
  Mat3<T> R;
  Vec3<T> p;
  // Motion in parent coordinates -> child coordinates.
  Motion<T> act_inv(const Motion<T>& m) const {
    return {R.transpose() * m.w, R.transpose() * (m.v - p.cross(m.w))};
  }
  // Force in child coordinates -> parent coordinates.
  Force<T> act_force(const Force<T>& f) const {
    const Vec3<T> fp = R * f.f;
    return {R * f.n + p.cross(fp), fp};
  }
};

template <typename T>
Motion<T> cross_motion(const Motion<T>& a, const Motion<T>& b) {
  return {a.w.cross(b.w), a.w.cross(b.v) + a.v.cross(b.w)};
}
template <typename T>
Force<T> cross_force(const Motion<T>& a, const Force<T>& f) {
  return {a.w.cross(f.n) + a.v.cross(f.f), a.w.cross(f.f)};
}

template <typename T>
struct Inertia {
  T mass;
  Vec3<T> com;
  Mat3<T> Ic;
  Force<T> operator*(const Motion<T>& m) const {
    const Vec3<T> f = mass * (m.v - com.cross(m.w));
    return {Ic * m.w + com.cross(f), f};
  }
};

// ------------------------------------------------------------------- RNEA
template <typename T>
Eigen::Matrix<T, kNv, 1> rnea(const T* x) {
  const auto& mdl = model();
  const T* q = x;
  const T* v = x + kNq;
  const T* a = x + kNq + kNv;
  const T* fext = x + kNq + 2 * kNv;

  std::array<Motion<T>, kBodies> vel, acc;
  std::array<Force<T>, kBodies> frc;
  std::array<Transform<T>, kBodies> X;  // X[i]: body i in its parent
  std::array<Mat3<T>, kBodies> R_world;
  std::array<Inertia<T>, kBodies> I;
  for (int i = 0; i < kBodies; ++i) {
    const BodyData& b = mdl[static_cast<std::size_t>(i)];
    I[static_cast<std::size_t>(i)] = {T(b.mass), b.com.cast<T>(), b.inertia.cast<T>()};
  }

  // Base: orientation from the quaternion (assumed unit), twist and
  // acceleration in the base frame; gravity as an upward base acceleration.
  const Eigen::Quaternion<T> quat(q[3], q[4], q[5], q[6]);
  R_world[0] = quat.toRotationMatrix();
  const Vec3<T> g_world(T(0.0), T(0.0), T(-9.81));
  vel[0] = {Vec3<T>(v[0], v[1], v[2]), Vec3<T>(v[3], v[4], v[5])};
  acc[0] = {Vec3<T>(a[0], a[1], a[2]),
            Vec3<T>(a[3], a[4], a[5]) - R_world[0].transpose() * g_world};

  // Forward pass.
  for (int i = 1; i < kBodies; ++i) {
    const auto si = static_cast<std::size_t>(i);
    const BodyData& b = mdl[si];
    const auto par = static_cast<std::size_t>(b.parent);
    const int j = i - 1;  // joint index
    const Vec3<T> axis = b.axis.cast<T>();
    const Eigen::AngleAxis<T> rot(q[7 + j], axis);
    X[si] = {b.R_place.cast<T>() * rot.toRotationMatrix(), b.p_place.cast<T>()};
    R_world[si] = R_world[par] * X[si].R;
    const Motion<T> S_qd{axis * v[6 + j], Vec3<T>::Zero()};
    const Motion<T> vp = X[si].act_inv(vel[par]);
    vel[si] = {vp.w + S_qd.w, vp.v};
    const Motion<T> ap = X[si].act_inv(acc[par]);
    const Motion<T> c = cross_motion(vel[si], S_qd);
    acc[si] = {ap.w + axis * a[6 + j] + c.w, ap.v + c.v};
  }
  // Body forces.
  for (int i = 0; i < kBodies; ++i) {
    const auto si = static_cast<std::size_t>(i);
    const Force<T> Iv = I[si] * vel[si];
    const Force<T> Ia = I[si] * acc[si];
    const Force<T> vx = cross_force(vel[si], Iv);
    frc[si] = {Ia.n + vx.n, Ia.f + vx.f};
  }
  // External loads (world frame, at the tip body origins).
  const int tips[2] = {kTipA, kTipB};
  for (int k = 0; k < 2; ++k) {
    const auto si = static_cast<std::size_t>(tips[k]);
    const T* e = fext + 6 * k;
    const Vec3<T> F(e[0], e[1], e[2]), N(e[3], e[4], e[5]);
    frc[si].f -= R_world[si].transpose() * F;
    frc[si].n -= R_world[si].transpose() * N;
  }
  // Backward pass.
  Eigen::Matrix<T, kNv, 1> tau;
  for (int i = kBodies - 1; i >= 1; --i) {
    const auto si = static_cast<std::size_t>(i);
    const BodyData& b = mdl[si];
    const auto par = static_cast<std::size_t>(b.parent);
    tau(6 + i - 1) = b.axis.cast<T>().dot(frc[si].n);
    const Force<T> fp = X[si].act_force(frc[si]);
    frc[par].n += fp.n;
    frc[par].f += fp.f;
  }
  for (int k = 0; k < 3; ++k) {
    tau(k) = frc[0].n(k);
    tau(3 + k) = frc[0].f(k);
  }
  return tau;
}

// ---------------------------------------------------------------- timing
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

volatile double g_sink = 0.0;

// Best-of-`batches` time per call, each batch repeated until >= min_time.
template <typename F>
double time_per_call(F&& fn, double min_time, int batches) {
  long reps = 1;
  for (;;) {
    const auto t0 = Clock::now();
    for (long r = 0; r < reps; ++r) fn();
    const double dt = seconds_since(t0);
    if (dt >= min_time) break;
    reps = dt <= 0 ? reps * 10
                   : std::max(reps * 2,
                              static_cast<long>(static_cast<double>(reps) * 1.2 * min_time / dt));
  }
  double best = 1e300;
  for (int b = 0; b < batches; ++b) {
    const auto t0 = Clock::now();
    for (long r = 0; r < reps; ++r) fn();
    best = std::min(best, seconds_since(t0) / static_cast<double>(reps));
  }
  return best;
}

std::vector<double> random_point(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> x(kNx);
  for (auto& e : x) e = u(rng);
  // Unit base quaternion.
  double n = 0;
  for (int k = 3; k < 7; ++k) n += x[static_cast<std::size_t>(k)] * x[static_cast<std::size_t>(k)];
  n = std::sqrt(n);
  for (int k = 3; k < 7; ++k) x[static_cast<std::size_t>(k)] /= n;
  return x;
}

struct Row {
  std::string name;
  std::string nnz;
  std::string instr;
  std::string nodes;
  std::string work;
  double seconds;
};

}  // namespace

int main(int argc, char** argv) {
  bool quick = false, jit = true;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
      jit = false;
    } else if (std::strcmp(argv[i], "--jit") == 0) {
      jit = true;
    } else if (std::strcmp(argv[i], "--no-jit") == 0) {
      jit = false;
    } else {
      std::fprintf(stderr, "usage: %s [--quick] [--jit | --no-jit]\n", argv[0]);
      return 2;
    }
  }
  const double min_time = quick ? 0.02 : 0.2;
  const int batches = quick ? 2 : 5;

  // ---- construction ----
  auto t0 = Clock::now();
  const sym::VectorX xs = sym::symbols("x", kNx);
  const Eigen::Matrix<sym::Expr, kNv, 1> tau_expr = rnea<sym::Expr>(xs.data());
  const double t_trace = seconds_since(t0);

  t0 = Clock::now();
  const sym::Function f("rnea", {{"x", xs}}, {{"tau", tau_expr}});
  const double t_compile = seconds_since(t0);

  t0 = Clock::now();
  const sym::Function jac = f.jacobian(0, 0);
  const double t_jac = seconds_since(t0);

  t0 = Clock::now();
  const sym::Function hess = f.lagrangian_hessian({0}, -1, 0);
  const double t_hess = seconds_since(t0);

  // Native code (Function::jit): the same programs compiled by the system C
  // compiler. Optional: reported as n/a if no compiler is available.
  sym::Function::JitOptions jopt;
  jopt.cache_dir = (std::filesystem::temp_directory_path() / "belay-bench-sym-jit").string();
  bool have_jit = jit;
  std::string jit_error = "skipped (--quick or --no-jit)";
  sym::Function fj, jj, hj;
  double t_jit = 0;
  t0 = Clock::now();
  if (jit) {
    try {
      fj = f.jit(jopt);
      jj = jac.jit(jopt);
      hj = hess.jit(jopt);
    } catch (const std::exception& e) {
      have_jit = false;
      jit_error = e.what();
    }
  }
  t_jit = seconds_since(t0);

  // ---- correctness sanity check (not a test: printed, and the exit status) ----
  std::mt19937 rng(7);
  const std::vector<double> x = random_point(rng);
  std::vector<double> lambda(kNv);
  for (auto& l : lambda) l = std::uniform_real_distribution<double>(-1, 1)(rng);
  const auto ref = rnea<double>(x.data());
  const auto val = f({x})[0];
  double max_err = 0;
  for (int i = 0; i < kNv; ++i)
    max_err = std::max(max_err, std::abs(val[static_cast<std::size_t>(i)] - ref(i)) /
                                    std::max(1.0, std::abs(ref(i))));
  // Jacobian column 10 (a joint angle) by central differences.
  double max_jerr = 0;
  {
    const int col = 10;
    std::vector<double> xp = x, xm = x;
    const double h = 1e-6;
    xp[col] += h;
    xm[col] -= h;
    const auto fp = rnea<double>(xp.data()), fm = rnea<double>(xm.data());
    const auto jnz = jac({x})[0];
    const sym::Sparsity& sp = jac.sparsity_out(0);
    for (int r = 0; r < kNv; ++r) {
      const int k = sp.find(r, col);
      const double an = k >= 0 ? jnz[static_cast<std::size_t>(k)] : 0.0;
      const double fd = (fp(r) - fm(r)) / (2 * h);
      max_jerr = std::max(max_jerr, std::abs(an - fd) / std::max(1.0, std::abs(fd)));
    }
  }

  // ---- evaluation timings ----
  auto ws_f = f.workspace();
  auto ws_j = jac.workspace();
  auto ws_h = hess.workspace();
  std::vector<double> out_f(static_cast<std::size_t>(f.nnz_out(0)));
  std::vector<double> out_j(static_cast<std::size_t>(jac.nnz_out(0)));
  std::vector<double> out_h(static_cast<std::size_t>(hess.nnz_out(0)));
  const double* in_f[1] = {x.data()};
  const double* in_h[2] = {x.data(), lambda.data()};
  double* o_f[1] = {out_f.data()};
  std::vector<double*> o_jfull(static_cast<std::size_t>(jac.n_out()), nullptr);
  o_jfull[0] = out_j.data();
  std::vector<double*> o_hfull(static_cast<std::size_t>(hess.n_out()), nullptr);
  o_hfull[0] = out_h.data();

  const double t_double = time_per_call(
      [&] {
        const auto r = rnea<double>(x.data());
        g_sink = g_sink + r(0);
      },
      min_time, batches);
  const double t_f = time_per_call(
      [&] {
        f.eval(in_f, o_f, ws_f.work.data());
        g_sink = g_sink + out_f[0];
      },
      min_time, batches);
  const double t_j = time_per_call(
      [&] {
        jac.eval(in_f, o_jfull.data(), ws_j.work.data());
        g_sink = g_sink + out_j[0];
      },
      min_time, batches);
  const double t_h = time_per_call(
      [&] {
        hess.eval(in_h, o_hfull.data(), ws_h.work.data());
        g_sink = g_sink + out_h[0];
      },
      min_time, batches);

  double t_fj = 0, t_jj = 0, t_hj = 0, jit_max_diff = 0;
  if (have_jit) {
    auto wj = fj.workspace();
    auto wjj = jj.workspace();
    auto whj = hj.workspace();
    std::vector<double> of(out_f.size()), oj(out_j.size()), oh(out_h.size());
    double* pf[1] = {of.data()};
    std::vector<double*> pj(static_cast<std::size_t>(jj.n_out()), nullptr),
        ph(static_cast<std::size_t>(hj.n_out()), nullptr);
    pj[0] = oj.data();
    ph[0] = oh.data();
    t_fj = time_per_call(
        [&] {
          fj.eval(in_f, pf, wj.work.data());
          g_sink = g_sink + of[0];
        },
        min_time, batches);
    t_jj = time_per_call(
        [&] {
          jj.eval(in_f, pj.data(), wjj.work.data());
          g_sink = g_sink + oj[0];
        },
        min_time, batches);
    t_hj = time_per_call(
        [&] {
          hj.eval(in_h, ph.data(), whj.work.data());
          g_sink = g_sink + oh[0];
        },
        min_time, batches);
    for (std::size_t k = 0; k < of.size(); ++k)
      jit_max_diff = std::max(jit_max_diff, std::abs(of[k] - out_f[k]));
    for (std::size_t k = 0; k < oj.size(); ++k)
      jit_max_diff = std::max(jit_max_diff, std::abs(oj[k] - out_j[k]));
    for (std::size_t k = 0; k < oh.size(); ++k)
      jit_max_diff = std::max(jit_max_diff, std::abs(oh[k] - out_h[k]));
  }

  // ---- report ----
  const sym::Sparsity& jsp = jac.sparsity_out(0);
  const sym::Sparsity& hsp = hess.sparsity_out(0);
  std::printf("# bench_sym%s: floating-base RNEA, 10 bodies (base + 5-link and 4-link chains)\n\n",
              quick ? " (--quick)" : "");
  std::printf(
      "inputs: %d (q %d = base pos 3 + quat 4 + joints %d; v %d; a %d; f_ext %d), outputs: %d\n",
      f.nnz_in(0), kNq, kJoints, kNv, kNv, kNf, f.nnz_out(0));
  std::printf(
      "Jacobian: %d x %d, %d nonzeros (%.1f%% dense); Lagrangian Hessian (lower): %d x %d, %d "
      "nonzeros "
      "(%.1f%% of the lower triangle)\n",
      jsp.rows(), jsp.cols(), jsp.nnz(), 100.0 * jsp.nnz() / static_cast<double>(jsp.numel()),
      hsp.rows(), hsp.cols(), hsp.nnz(), 100.0 * hsp.nnz() / (hsp.rows() * (hsp.rows() + 1) / 2.0));
  std::printf("check: max rel. error f vs double %.2e, Jacobian column vs FD %.2e\n\n", max_err,
              max_jerr);

  const std::vector<Row> rows = {
      {"double RNEA (template)", std::to_string(kNv), "-", "-", "-", t_double},
      {"f = tau(x)", std::to_string(f.nnz_out(0)), std::to_string(f.n_instructions()),
       std::to_string(f.n_nodes()), std::to_string(f.n_work()), t_f},
      {"J = dtau/dx", std::to_string(jsp.nnz()), std::to_string(jac.n_instructions()),
       std::to_string(jac.n_nodes()), std::to_string(jac.n_work()), t_j},
      {"H = d2(lambda^T tau)/dx2", std::to_string(hsp.nnz()), std::to_string(hess.n_instructions()),
       std::to_string(hess.n_nodes()), std::to_string(hess.n_work()), t_h},
  };
  std::printf(
      "| function | output nnz | instructions | operations | work doubles | time/call [us] | time "
      "/ f |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows)
    std::printf("| %s | %s | %s | %s | %s | %.3f | %.2f |\n", r.name.c_str(), r.nnz.c_str(),
                r.instr.c_str(), r.nodes.c_str(), r.work.c_str(), 1e6 * r.seconds, r.seconds / t_f);
  if (have_jit) {
    std::printf("| f, native (jit) | %d | | | | %.3f | %.2f |\n", f.nnz_out(0), 1e6 * t_fj,
                t_fj / t_f);
    std::printf("| J, native (jit) | %d | | | | %.3f | %.2f |\n", jsp.nnz(), 1e6 * t_jj,
                t_jj / t_f);
    std::printf("| H, native (jit) | %d | | | | %.3f | %.2f |\n", hsp.nnz(), 1e6 * t_hj,
                t_hj / t_f);
  }
  std::printf("\nratios: J/f = %.2f, H/f = %.2f (time); J/f = %.2f, H/f = %.2f (instructions)\n\n",
              t_j / t_f, t_h / t_f,
              static_cast<double>(jac.n_instructions()) / static_cast<double>(f.n_instructions()),
              static_cast<double>(hess.n_instructions()) / static_cast<double>(f.n_instructions()));

  std::printf("| construction step | time [ms] |\n|---|---:|\n");
  std::printf("| trace RNEA<Expr> | %.2f |\n", 1e3 * t_trace);
  std::printf("| compile f | %.2f |\n", 1e3 * t_compile);
  std::printf("| jacobian (build + compile) | %.2f |\n", 1e3 * t_jac);
  std::printf("| lagrangian_hessian (build + compile) | %.2f |\n", 1e3 * t_hess);
  std::printf("| total | %.2f |\n", 1e3 * (t_trace + t_compile + t_jac + t_hess));
  if (have_jit)
    std::printf("| jit of f, J, H (C compiler, or cache hit) | %.2f |\n", 1e3 * t_jit);
  else
    std::printf("\njit: not available (%s)\n", jit_error.substr(0, 200).c_str());
  if (have_jit)
    std::printf(
        "\njit vs interpreter: max |difference| %.3g; native ratios J/f = %.2f, H/f = %.2f\n",
        jit_max_diff, t_jj / t_fj, t_hj / t_fj);
  std::printf("\nlive expression nodes: %zu\n", sym::live_nodes());

  const bool ok = max_err < 1e-9 && max_jerr < 1e-5;
  if (!ok) std::printf("\nERROR: the traced Function disagrees with the double instantiation\n");
  return ok ? 0 : 1;
}
