// bench_rbd: time per call of the rigid-body algorithms on the rope-biped (double).
// Best of several batches (std::chrono::steady_clock); prints a markdown table.
// Usage: bench_rbd [urdf]   (default: the repository's rope_biped.urdf)
#include <chrono>
#include <cstdio>
#include <functional>
#include <random>
#include <string>

#include "belay/rbd.hpp"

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

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : BELAY_ROPE_BIPED_URDF;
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
  return 0;
}
