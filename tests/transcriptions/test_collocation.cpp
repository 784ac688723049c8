// Tests of direct collocation (transcriptions/direct_collocation): the Radau scheme against known
// values, NLP sizes and sparsity counted by hand, exactness on polynomial solutions, running-cost
// quadrature, time modes, exact derivatives against finite differences, the plugin's options,
// and B1 / B3 solved with Ipopt from their configs against multiple shooting.
#include <Eigen/LU>
#include <belay/config.hpp>
#include <belay/plugin.hpp>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <stdexcept>

#include "belay/nlp/derivative_check.hpp"
#include "belay/run/setup.hpp"
#include "belay/transcriptions/direct_collocation.hpp"
#include "test_helpers.hpp"

using namespace belay;
using namespace belay::test;
using transcriptions::CollocationDiscretization;
using transcriptions::CollocationMethod;
using transcriptions::DirectCollocation;

namespace {

std::unique_ptr<CollocationDiscretization> collocate(const ocp::Problem& pb, CollocationMethod m,
                                                     int degree = 3) {
  auto d = DirectCollocation(m, degree).transcribe(pb, nullptr);
  auto* c = dynamic_cast<CollocationDiscretization*>(d.get());
  REQUIRE(c != nullptr);
  (void)d.release();
  return std::unique_ptr<CollocationDiscretization>(c);
}

int row_count(const nlp::Pattern& p, int r) {
  int n = 0;
  for (int k = 0; k < p.nnz(); ++k) n += p.row[k] == r ? 1 : 0;
  return n;
}

}  // namespace

TEST_CASE("radau scheme: points, weights and differentiation matrix", "[collocation]") {
  using transcriptions::radau_scheme;
  const double r6 = std::sqrt(6.0);
  SECTION("degree 1 is backward Euler") {
    const auto s = radau_scheme(1);
    REQUIRE(s.tau.size() == 2);
    CHECK(s.tau[0] == 0);
    CHECK(s.tau[1] == 1);
    CHECK(s.D(0, 0) == Approx(-1));
    CHECK(s.D(0, 1) == Approx(1));
    CHECK(s.weights[0] == Approx(1));
  }
  SECTION("degree 2: 1/3 and 1, weights 3/4 and 1/4, Radau IIA matrix") {
    const auto s = radau_scheme(2);
    REQUIRE(s.tau.size() == 3);
    CHECK(s.tau[1] == Approx(1.0 / 3).epsilon(1e-15));
    CHECK(s.tau[2] == 1);
    CHECK(s.weights[0] == Approx(0.75).epsilon(1e-14));
    CHECK(s.weights[1] == Approx(0.25).epsilon(1e-14));
    // The Butcher matrix A of Radau IIA is the inverse of D's columns 1..d.
    const Eigen::MatrixXd A = s.D.rightCols(2).inverse();
    CHECK(A(0, 0) == Approx(5.0 / 12));
    CHECK(A(0, 1) == Approx(-1.0 / 12));
    CHECK(A(1, 0) == Approx(3.0 / 4));
    CHECK(A(1, 1) == Approx(1.0 / 4));
  }
  SECTION("degree 3: (4 -+ sqrt 6)/10 and 1, weights (16 -+ sqrt 6)/36 and 1/9") {
    const auto s = radau_scheme(3);
    REQUIRE(s.tau.size() == 4);
    CHECK(s.tau[1] == Approx((4 - r6) / 10).epsilon(1e-14));
    CHECK(s.tau[2] == Approx((4 + r6) / 10).epsilon(1e-14));
    CHECK(s.tau[3] == 1);
    CHECK(s.weights[0] == Approx((16 - r6) / 36).epsilon(1e-14));
    CHECK(s.weights[1] == Approx((16 + r6) / 36).epsilon(1e-14));
    CHECK(s.weights[2] == Approx(1.0 / 9).epsilon(1e-14));
  }
  SECTION("degrees 1..5: exact differentiation of degree <= d, quadrature of degree <= 2d - 2") {
    for (int d = 1; d <= 5; ++d) {
      INFO("degree " << d);
      const auto s = radau_scheme(d);
      REQUIRE(s.D.rows() == d);
      REQUIRE(s.D.cols() == d + 1);
      for (int j = 1; j <= d; ++j) {
        CHECK(s.tau[static_cast<std::size_t>(j)] > s.tau[static_cast<std::size_t>(j) - 1]);
        for (int q = 0; q <= d; ++q) {
          double dq = 0;
          for (int i = 0; i <= d; ++i)
            dq += s.D(j - 1, i) * std::pow(s.tau[static_cast<std::size_t>(i)], q);
          const double expect =
              q == 0 ? 0.0 : q * std::pow(s.tau[static_cast<std::size_t>(j)], q - 1);
          CHECK(dq == Approx(expect).margin(1e-11));
        }
      }
      for (int q = 0; q <= 2 * d - 2; ++q) {
        double integral = 0;
        for (int j = 1; j <= d; ++j)
          integral += s.weights[static_cast<std::size_t>(j) - 1] *
                      std::pow(s.tau[static_cast<std::size_t>(j)], q);
        CHECK(integral == Approx(1.0 / (q + 1)).epsilon(1e-12));
      }
      // The points are the roots of P_d(2t - 1) - P_{d-1}(2t - 1): check against P's recurrence.
      for (int j = 1; j <= d; ++j) {
        const double x = 2 * s.tau[static_cast<std::size_t>(j)] - 1;
        double p0 = 1, p1 = x;
        for (int m = 1; m < d; ++m) {
          const double p2 = ((2.0 * m + 1) * x * p1 - m * p0) / (m + 1.0);
          p0 = p1;
          p1 = p2;
        }
        CHECK(std::abs(p1 - p0) < 1e-13);
      }
    }
  }
  CHECK_THROWS_AS(radau_scheme(0), std::invalid_argument);
  CHECK_THROWS_AS(DirectCollocation(CollocationMethod::radau, 6), std::invalid_argument);
  CHECK_THROWS_AS(DirectCollocation(CollocationMethod::radau, 0), std::invalid_argument);
  CHECK_NOTHROW(DirectCollocation(CollocationMethod::hermite_simpson, 0));  // degree unused
}

TEST_CASE("hermite-simpson: sizes, layout and sparsity counted by hand", "[collocation]") {
  // Double integrator p' = v, v' = a; N = 3; per interval [x_k (2), u_k (1), x_{k+1/2} (2)].
  const int N = 3;
  const double T = 1.5, h = T / N;
  const ocp::Problem pb = double_integrator_problem(fixed_horizon(N, T));
  auto d = collocate(pb, CollocationMethod::hermite_simpson);
  auto& nlp = d->nlp();
  const auto& L = d->layout();
  CHECK(L.n_inner == 1);
  CHECK(L.stride() == 5);
  CHECK(nlp.n_var() == 3 * 5 + 2);          // 17
  CHECK(nlp.n_con() == N * 2 + N * 2 + 2);  // Simpson, Hermite, initial rows: 14
  CHECK(L.u(1) == 7);
  CHECK(L.inner(1, 0) == 8);
  CHECK(L.x(N) == 15);
  const auto vb = nlp.variable_blocks();
  REQUIRE(vb.size() == 3 * 3 + 1);
  CHECK(vb[2].name == "c_0");
  CHECK(vb[2].offset == 3);
  CHECK(vb[2].size == 2);
  const auto cb = nlp.constraint_blocks();
  REQUIRE(cb.size() == 3);
  CHECK(cb[0].name == "simpson_defect");
  CHECK(cb[0].size == 6);
  CHECK(cb[1].name == "hermite_midpoint");
  CHECK(cb[1].offset == 6);
  CHECK(cb[2].name == "initial");

  // Simpson p-row: p_k, v_k, v_m, p_{k+1}, v_{k+1} (5); v-row: v_k, a_k, v_{k+1} (3).
  // Hermite p-row: p_k, v_k, p_m, p_{k+1}, v_{k+1} (5); v-row: v_k, v_m, v_{k+1} (3; the a_k of
  // f_k - f_{k+1} cancels with piecewise-constant controls). Initial rows: 1 each.
  const auto& J = nlp.jacobian_pattern();
  CHECK(J.nnz() == N * (5 + 3 + 5 + 3) + 2);
  std::vector<double> jv(static_cast<std::size_t>(J.nnz()));
  REQUIRE(nlp.eval_jac_g(random_point(nlp.n_var(), 4), jv));
  auto value = [&](int r, int c) {
    const int i = find(J, r, c);
    REQUIRE(i >= 0);
    return jv[static_cast<std::size_t>(i)];
  };
  for (int k = 0; k < N; ++k) {
    const int s = 2 * k, m = 2 * N + 2 * k;  // first Simpson and Hermite rows of interval k
    const int xk = L.x(k), xm = L.inner(k, 0), xn = L.x(k + 1), a = L.u(k);
    CHECK(row_count(J, s) == 5);
    CHECK(row_count(J, s + 1) == 3);
    CHECK(row_count(J, m) == 5);
    CHECK(row_count(J, m + 1) == 3);
    CHECK(value(s, xk) == Approx(-1));
    CHECK(value(s, xk + 1) == Approx(-h / 6));
    CHECK(value(s, xm + 1) == Approx(-4 * h / 6));
    CHECK(value(s, xn) == Approx(1));
    CHECK(value(s + 1, a) == Approx(-h));
    CHECK(value(m, xk) == Approx(-0.5));
    CHECK(value(m, xk + 1) == Approx(-h / 8));
    CHECK(value(m, xm) == Approx(1));
    CHECK(value(m, xn + 1) == Approx(h / 8));
    CHECK(find(J, m + 1, a) < 0);
    CHECK(value(m + 1, xm + 1) == Approx(1));
  }
  // Hessian: linear dynamics; the costs give (a_k, a_k) and (p_N, p_N), (v_N, v_N).
  CHECK(nlp.hessian_pattern().nnz() == N + 2);
}

TEST_CASE("radau: sizes, layout and sparsity counted by hand", "[collocation]") {
  // Degree 3, N = 2: per interval [x_k (2), u_k (1), X_1 (2), X_2 (2)], X_3 = x_{k+1}.
  const int N = 2;
  const ocp::Problem pb = double_integrator_problem(fixed_horizon(N, 1.0));
  auto d = collocate(pb, CollocationMethod::radau, 3);
  auto& nlp = d->nlp();
  const auto& L = d->layout();
  CHECK(L.n_inner == 2);
  CHECK(nlp.n_var() == 2 * 7 + 2);      // 16
  CHECK(nlp.n_con() == N * 3 * 2 + 2);  // 3 points x 2 states per interval, initial rows: 14
  const auto cb = nlp.constraint_blocks();
  REQUIRE(cb.size() == 2);
  CHECK(cb[0].name == "radau_collocation");
  CHECK(cb[0].size == 12);
  // Row (j, p): the 4 p's of the interval (D is dense) and v_j; row (j, v): the 4 v's and a_k.
  const auto& J = nlp.jacobian_pattern();
  CHECK(J.nnz() == N * 3 * 2 * 5 + 2);
  for (int r = 0; r < 12; ++r) CHECK(row_count(J, r) == 5);
  CHECK(find(J, 0, L.x(0) + 1) < 0);  // v_0 is not a collocation point: not in the p-rows
  CHECK(find(J, 0, L.inner(0, 0) + 1) >= 0);
  CHECK(find(J, 5, L.x(1)) < 0);  // the v-row of X_3 reads no p
  CHECK(find(J, 5, L.u(0)) >= 0);
  CHECK(find(J, 6, L.x(1)) >= 0);        // interval 1 starts at x_1
  CHECK(find(J, 6, L.inner(0, 1)) < 0);  // and does not read interval 0's inner points
  CHECK(nlp.hessian_pattern().nnz() == N + 2);

  SECTION("degree 1 has no inner points") {
    auto d1 = collocate(pb, CollocationMethod::radau, 1);
    CHECK(d1->layout().n_inner == 0);
    CHECK(d1->nlp().n_var() == 3 * N + 2);
    CHECK(d1->nlp().n_con() == 2 * N + 2);
    // p_{k+1} - p_k - h v_{k+1}: 3 entries; v_{k+1} - v_k - h a_k: 3 entries.
    CHECK(d1->nlp().jacobian_pattern().nnz() == N * 6 + 2);
  }
}

TEST_CASE("collocation: cart-pole Jacobian and Hessian nonzeros counted by hand", "[collocation]") {
  // f = [dq1, dq2, ddq1(q2, dq2, u), ddq2(q2, dq2, u)]; initial and final states are boxes and
  // the cost h u_k^2 gives (u_k, u_k).
  const int N = 4;
  const ocp::Problem pb = cart_pole_problem(N);
  SECTION("hermite-simpson") {
    // Simpson rows: q1: q1_k, q1_k+1, dq1 at 3 points (5); q2: 5; dq1: dq1_k, dq1_k+1, q2 and dq2
    // at 3 points, u (9); dq2: dq2 at 3 points (its own identity terms among them), q2 at 3
    // points, u (7). Hermite rows: q1: q1_m, q1_k, q1_k+1, dq1_k, dq1_k+1 (5); q2: 5;
    // dq1: dq1_m, dq1_k, dq1_k+1, q2 and dq2 at the ends, u (8); dq2: dq2_m, dq2 and q2 at the
    // ends, u (6). 50 per interval.
    auto d = collocate(pb, CollocationMethod::hermite_simpson);
    CHECK(d->nlp().jacobian_pattern().nnz() == 50 * N);
    // Per state point (q2, q2), (dq2, q2), (dq2, dq2), nodes shared by two intervals, and
    // (u_k, q2) at the 3 points of interval k, and (u_k, u_k): 3 (N + 1) + 3 N + 3 N + N.
    CHECK(d->nlp().hessian_pattern().nnz() == 10 * N + 3);
  }
  SECTION("radau 3") {
    // Per Radau point: q1: 4 q1's of D and dq1_j (5); q2: 5; dq1: 4 dq1's, q2_j, dq2_j, u (7);
    // dq2: 4 dq2's (dq2_j among them), q2_j, u (6). 23 per point, 3 points per interval.
    auto d = collocate(pb, CollocationMethod::radau, 3);
    CHECK(d->nlp().jacobian_pattern().nnz() == 69 * N);
    // 4 entries per Radau point (as above, with (u_k, q2_j)), none shared, and (u_k, u_k).
    CHECK(d->nlp().hessian_pattern().nnz() == 13 * N);
  }
}

TEST_CASE("collocation: the Hessian of nonlinear dynamics lives on the collocation points",
          "[collocation]") {
  const int N = 4;
  ocp::Problem pb(std::make_shared<Pendulum>());
  pb.set_horizon(fixed_horizon(N, 2.0));
  SECTION("hermite-simpson: theta at every node and midpoint (nodes shared by two intervals)") {
    auto d = collocate(pb, CollocationMethod::hermite_simpson);
    const auto& H = d->nlp().hessian_pattern();
    CHECK(H.nnz() == (N + 1) + N);
    for (int k = 0; k <= N; ++k) CHECK(find(H, d->layout().x(k), d->layout().x(k)) >= 0);
    check_derivatives_at_random_points(d->nlp());
  }
  SECTION("radau 3: theta at the 3 Radau points of each interval, not at x_0") {
    auto d = collocate(pb, CollocationMethod::radau, 3);
    const auto& H = d->nlp().hessian_pattern();
    CHECK(H.nnz() == N * 3);
    CHECK(find(H, 0, 0) < 0);
    CHECK(find(H, d->layout().x(N), d->layout().x(N)) >= 0);
    check_derivatives_at_random_points(d->nlp());
  }
}

TEST_CASE("collocation: defects vanish on an exact polynomial solution", "[collocation]") {
  // p' = v, v' = a with constant a: p is quadratic; Simpson/Hermite (cubic) and Radau d >= 2 are
  // exact.
  const int N = 3;
  const double T = 1.2, a = 0.7, p0 = 0.3, v0 = -0.4;
  ocp::Problem pb(std::make_shared<DoubleIntegrator>());
  pb.set_horizon(fixed_horizon(N, T));
  for (auto [m, deg] :
       {std::pair{CollocationMethod::hermite_simpson, 3}, std::pair{CollocationMethod::radau, 2},
        std::pair{CollocationMethod::radau, 3}, std::pair{CollocationMethod::radau, 5}}) {
    auto d = collocate(pb, m, deg);
    auto& nlp = d->nlp();
    const auto& L = d->layout();
    std::vector<double> z(static_cast<std::size_t>(nlp.n_var()), 0.0);
    auto set_state = [&](int at, double t) {
      z[static_cast<std::size_t>(at)] = p0 + v0 * t + 0.5 * a * t * t;
      z[static_cast<std::size_t>(at) + 1] = v0 + a * t;
    };
    const double h = T / N;
    for (int k = 0; k <= N; ++k) {
      set_state(L.x(k), k * h);
      if (k == N) break;
      z[static_cast<std::size_t>(L.u(k))] = a;
      for (int j = 0; j < L.n_inner; ++j)
        set_state(L.inner(k, j), (k + d->inner_tau()[static_cast<std::size_t>(j)]) * h);
    }
    std::vector<double> g(static_cast<std::size_t>(nlp.n_con()));
    REQUIRE(nlp.eval_g(z, g));
    for (double v : g) CHECK(std::abs(v) < 1e-13);
    // points() lists the same states at their times.
    const auto pts = d->points(z);
    REQUIRE(pts.time.size() == static_cast<std::size_t>(N * (L.n_inner + 1) + 1));
    for (std::size_t i = 0; i < pts.time.size(); ++i) {
      const double t = pts.time[i];
      CHECK(pts.x(0, static_cast<Eigen::Index>(i)) == Approx(p0 + v0 * t + 0.5 * a * t * t));
    }
    CHECK(pts.node.front());
    CHECK(pts.interval.back() == N);
  }
}

TEST_CASE("collocation: running costs use the method's quadrature", "[collocation]") {
  const int N = 4;
  const double T = 2.0, h = T / N;
  ocp::Problem pb(std::make_shared<Clock>());
  pb.set_horizon(fixed_horizon(N, T));
  auto term =
      std::make_shared<FnTerm>("quadrature", ocp::Placement::all_nodes(),
                               [](const ocp::Stage& s) { return running_output(s.x[0] * s.x[0]); });
  pb.add_term(term);
  // x = t at every point: int_0^T t^2 = T^3/3, exact for Simpson and Radau d >= 2.
  auto at_times = [&](const CollocationDiscretization& d) {
    const auto& L = d.layout();
    std::vector<double> z(static_cast<std::size_t>(d.nlp().n_var()), 0.0);
    for (int k = 0; k <= N; ++k) {
      z[static_cast<std::size_t>(L.x(k))] = k * h;
      for (int j = 0; k < N && j < L.n_inner; ++j)
        z[static_cast<std::size_t>(L.inner(k, j))] =
            (k + d.inner_tau()[static_cast<std::size_t>(j)]) * h;
    }
    return z;
  };
  for (auto [m, deg] :
       {std::pair{CollocationMethod::hermite_simpson, 3}, std::pair{CollocationMethod::radau, 2},
        std::pair{CollocationMethod::radau, 4}}) {
    auto d = collocate(pb, m, deg);
    double f = 0;
    REQUIRE(d->nlp().eval_f(at_times(*d), f));
    CHECK(f == Approx(T * T * T / 3).epsilon(1e-13));
    for (const auto& fam : d->nlp().families())
      if (fam.name == "quadrature") CHECK(fam.cost_instances == N);
  }
  // Radau degree 1: the right Riemann sum h sum x_{k+1}^2.
  auto d1 = collocate(pb, CollocationMethod::radau, 1);
  double f = 0, expect = 0;
  for (int k = 1; k <= N; ++k) expect += h * (k * h) * (k * h);
  REQUIRE(d1->nlp().eval_f(at_times(*d1), f));
  CHECK(f == Approx(expect).epsilon(1e-13));
}

TEST_CASE("collocation: free T and per-interval dt", "[collocation]") {
  SECTION("free T is the last variable and scales every defect") {
    const int N = 3;
    ocp::Horizon h;
    h.intervals = N;
    h.mode = ocp::TimeMode::free;
    h.T = 2;
    h.T_min = 0.5;
    h.T_max = 4;
    const ocp::Problem pb = double_integrator_problem(h);
    for (auto m : {CollocationMethod::hermite_simpson, CollocationMethod::radau}) {
      auto d = collocate(pb, m, 2);
      auto& nlp = d->nlp();
      const auto& L = d->layout();
      CHECK(L.np == 1);
      CHECK(L.p() == nlp.n_var() - 1);
      std::vector<double> xl(nlp.n_var()), xu(nlp.n_var()), gl(nlp.n_con()), gu(nlp.n_con());
      nlp.bounds(xl, xu, gl, gu);
      CHECK(xl[L.p()] == 0.5);
      CHECK(xu[L.p()] == 4);
      auto z = random_point(nlp.n_var(), 9);
      z[L.p()] = 3.0;
      const auto t = d->trajectories(z);
      CHECK(t.time[1] == Approx(1.0));
      CHECK(t.time[3] == Approx(3.0));
      CHECK(t.p[0] == 3.0);
      check_derivatives_at_random_points(nlp, {{L.p(), 2.0}});
    }
  }
  SECTION("per-interval dt: the last control, in the interval's defects, in trajectory times") {
    const int N = 3;
    ocp::Horizon h;
    h.intervals = N;
    h.mode = ocp::TimeMode::per_interval;
    h.dt_min = 0.1;
    h.dt_max = 0.9;
    h.dt_guess = 0.4;
    ocp::Problem pb = double_integrator_problem(h);
    pb.add_term(std::make_shared<FnTerm>(
        "running", ocp::Placement::intervals(),
        [](const ocp::Stage& s) { return running_output(s.u[0] * s.u[0] * s.x[0] + s.dt); }, true));
    for (auto m : {CollocationMethod::hermite_simpson, CollocationMethod::radau}) {
      auto d = collocate(pb, m, 3);
      auto& nlp = d->nlp();
      const auto& L = d->layout();
      CHECK(L.nu == 2);
      CHECK(nlp.n_var() == N * (2 + 2 + L.n_inner * 2) + 2);
      std::vector<double> xl(nlp.n_var()), xu(nlp.n_var()), gl(nlp.n_con()), gu(nlp.n_con()),
          x0(nlp.n_var());
      nlp.bounds(xl, xu, gl, gu);
      nlp.initial_guess(x0);
      const auto& J = nlp.jacobian_pattern();
      // The first defect row of interval k: Simpson rows come 2 per interval, Radau 3 x 2.
      const int per_interval = m == CollocationMethod::hermite_simpson ? 2 : 6;
      for (int k = 0; k < N; ++k) {
        CHECK(xl[L.dt(k)] == 0.1);
        CHECK(x0[L.dt(k)] == 0.4);
        CHECK(find(J, per_interval * k, L.dt(k)) >= 0);
        if (k + 1 < N) CHECK(find(J, per_interval * k, L.dt(k + 1)) < 0);
      }
      auto z = random_point(nlp.n_var(), 5);
      z[L.dt(0)] = 0.2;
      z[L.dt(1)] = 0.5;
      z[L.dt(2)] = 0.25;
      const auto t = d->trajectories(z);
      CHECK(t.time[3] == Approx(0.95));
      CHECK(t.control_names == std::vector<std::string>{"a", "dt"});
      CHECK(d->points(z).time.back() == Approx(0.95));
      std::vector<std::pair<int, double>> dts;
      for (int k = 0; k < N; ++k) dts.emplace_back(L.dt(k), 0.3);
      check_derivatives_at_random_points(nlp, dts);
    }
  }
  SECTION("dt_per_action: one row per pair of intervals inside each span") {
    ocp::Horizon h;
    h.intervals = 5;
    h.mode = ocp::TimeMode::per_interval;
    h.dt_min = 0.1;
    h.dt_max = 0.9;
    h.dt_guess = 0.4;
    h.dt_per_action = true;
    ocp::Problem pb(std::make_shared<DoubleIntegrator>());
    pb.set_horizon(h);
    ocp::Schedule s;
    s.append("stance", 3);
    s.append("flight", 2);
    pb.set_schedule(s);
    auto d = collocate(pb, CollocationMethod::hermite_simpson);
    const auto fams = d->nlp().families();
    REQUIRE(fams.size() == 3);
    CHECK(fams[2].name == "dt_per_action");
    CHECK(fams[2].rows == 2 + 1);
    ocp::Problem no_schedule(std::make_shared<DoubleIntegrator>());
    no_schedule.set_horizon(h);
    CHECK_THROWS_WITH(collocate(no_schedule, CollocationMethod::radau),
                      Catch::Matchers::Contains("schedule"));
  }
}

TEST_CASE("collocation: nonlinear problems, exact derivatives equal finite differences",
          "[collocation]") {
  ocp::Problem pb = cart_pole_problem(3);
  pb.add_term(std::make_shared<FnTerm>(
      "running", ocp::Placement::intervals(),
      [](const ocp::Stage& s) {
        return running_output(s.x[1] * s.x[1] + s.u[0] * s.u[0] + s.x[2] * s.u[0]);
      },
      true));
  auto tracking =
      std::make_shared<FnTerm>("path", ocp::Placement::all_nodes(), [](const ocp::Stage& s) {
        using sym::cos;
        return rows_output(vec({cos(s.x[1]) * s.params[0] + s.x[0] * s.x[3]}), {-1}, {1});
      });
  tracking->with_stage_params(1, [](int node, std::span<double> v) { v[0] = 1.0 + node; });
  pb.add_term(tracking);
  for (int deg = 1; deg <= 5; ++deg) {
    INFO("radau degree " << deg);
    auto d = collocate(pb, CollocationMethod::radau, deg);
    CHECK(d->nlp().n_con() == 3 * deg * 4 + 4);
    check_derivatives_at_random_points(d->nlp());
  }
  auto d = collocate(pb, CollocationMethod::hermite_simpson);
  CHECK(d->nlp().n_con() == 3 * 2 * 4 + 4);
  check_derivatives_at_random_points(d->nlp());
  const ocp::Problem b = brachistochrone_problem(3);
  for (auto m : {CollocationMethod::hermite_simpson, CollocationMethod::radau}) {
    auto db = collocate(b, m, 3);
    check_derivatives_at_random_points(db->nlp(), {{db->layout().p(), 1.5}});
  }
}

TEST_CASE("collocation: bounds, guesses, boxes on mesh nodes, trajectories", "[collocation]") {
  const int N = 2;
  ocp::Problem pb(std::make_shared<DoubleIntegrator>());
  pb.set_horizon(fixed_horizon(N, 1.0));
  ocp::Guess g;
  for (int k = 0; k <= N; ++k) g.x.push_back({1.0 * k, -2.0 * k});
  for (int k = 0; k < N; ++k) g.u.push_back({0.5 + k});
  pb.set_guess(g);
  pb.add_term(fix("start", ocp::Placement::initial(), {{"p", 0.25}}));
  auto d = collocate(pb, CollocationMethod::radau, 3);
  auto& nlp = d->nlp();
  const auto& L = d->layout();
  std::vector<double> xl(nlp.n_var()), xu(nlp.n_var()), gl(nlp.n_con()), gu(nlp.n_con()),
      x0(nlp.n_var());
  nlp.bounds(xl, xu, gl, gu);
  nlp.initial_guess(x0);
  CHECK(xl[L.x(0)] == 0.25);
  CHECK(x0[L.x(0)] == 0.25);  // clipped into the box
  const double tau1 = d->inner_tau()[0];
  CHECK(x0[L.inner(0, 0)] == Approx(tau1));  // interpolated between 0 and 1
  CHECK(x0[L.inner(1, 1) + 1] == Approx(-2 - 2 * d->inner_tau()[1]));
  CHECK(xl[L.inner(0, 0)] == -10);  // the model's bounds, not the box of node 0
  CHECK(xl[L.inner(0, 0) + 1] == -20);
  CHECK(x0[L.u(1)] == 1.5);
  std::vector<double> z(static_cast<std::size_t>(nlp.n_var()));
  for (std::size_t i = 0; i < z.size(); ++i) z[i] = 0.1 * static_cast<double>(i);
  const auto t = d->trajectories(z);
  REQUIRE(t.x.cols() == N + 1);
  REQUIRE(t.u.cols() == N);
  CHECK(t.x(1, 2) == z[static_cast<std::size_t>(L.x(2) + 1)]);
  CHECK(t.u(0, 1) == z[static_cast<std::size_t>(L.u(1))]);
  CHECK(t.time[2] == Approx(1.0));
  z.pop_back();
  CHECK_THROWS_AS(d->trajectories(z), std::invalid_argument);
  CHECK_THROWS_AS(d->points(z), std::invalid_argument);
  ocp::Problem bad = double_integrator_problem(fixed_horizon(2, 1));
  bad.add_term(fix("bad_box", ocp::Placement::initial(), {{"q", 0}}));
  CHECK_THROWS_WITH(
      collocate(bad, CollocationMethod::hermite_simpson),
      Catch::Matchers::Contains("bad_box") && Catch::Matchers::Contains("unknown variable"));
}

// ---- the plugin and the configs ----

namespace {

plugin::Registry build_tree_registry() {
  const auto o = plugin::SearchOptions::only({BELAY_TEST_PLUGIN_DIR});
  return plugin::Registry(o);
}

}  // namespace

TEST_CASE("direct_collocation loads as a plugin with validated options", "[collocation][plugin]") {
  namespace cfg = belay::config;
  const auto registry = build_tree_registry();
  const auto& info = registry.find("transcription", "direct_collocation");
  CHECK(info.schema.find("method") != nullptr);
  CHECK(info.schema.find("degree") != nullptr);
  const auto hs = registry.create<ocp::Transcription>("direct_collocation");
  CHECK(hs->name() == "direct_collocation");
  const auto* dc = dynamic_cast<const DirectCollocation*>(hs.get());
  REQUIRE(dc != nullptr);
  CHECK(dc->method() == CollocationMethod::hermite_simpson);
  const auto r2 = registry.create<ocp::Transcription>("direct_collocation",
                                                      cfg::parse("{method: radau, degree: 2}"));
  const auto* dr = dynamic_cast<const DirectCollocation*>(r2.get());
  REQUIRE(dr != nullptr);
  CHECK(dr->method() == CollocationMethod::radau);
  CHECK(dr->degree() == 2);
  // Ignores an integrator; transcribes B1.
  const auto d = r2->transcribe(cart_pole_problem(10), registry.create<ocp::Integrator>("rk4"));
  CHECK(d->nlp().n_var() == 10 * (4 + 1 + 4) + 4);
  CHECK(d->nlp().n_con() == 10 * 2 * 4);
  for (const char* bad :
       {"{method: radau, degree: 0}", "{method: radau, degree: 6}", "{method: radau, degree: 2.5}",
        "{method: gauss}", "{method: hermite_simpson, degree: 3}", "{integrator: rk4}"}) {
    INFO(bad);
    CHECK_THROWS_AS(
        (void)registry.create<ocp::Transcription>("direct_collocation", cfg::parse(bad)),
        cfg::ConfigError);
  }
  try {
    (void)registry.create<ocp::Transcription>("direct_collocation",
                                              cfg::parse("{method: radau, degree: 7}"));
  } catch (const cfg::ConfigError& e) {
    CHECK_THAT(e.key(), Catch::Matchers::Contains("degree"));
  }
}

#ifdef BELAY_TEST_HAVE_IPOPT
namespace {

struct Solved {
  double objective = 0, T = 0;
  int n_var = 0, n_con = 0, iterations = 0;
  bool success = false;
};

Solved solve_config(const std::string& file, std::vector<std::string> sets) {
  auto registry = build_tree_registry();
  sets.emplace_back("solver.options={tol: 1.0e-8, print_level: 0, sb: 'yes'}");
  run::Setup s = run::load_setup(std::string(BELAY_TEST_SOURCE_DIR) + "/" + file, sets, registry);
  auto disc = s.transcription->transcribe(*s.problem, s.integrator);
  const nlp::Result r = s.solver->solve(disc->nlp());
  Solved out;
  out.success = r.stats.success;
  out.objective = r.stats.objective;
  out.iterations = r.stats.iterations;
  out.n_var = disc->nlp().n_var();
  out.n_con = disc->nlp().n_con();
  const auto t = disc->trajectories(r.solution.x);
  out.T = t.time.back();
  return out;
}

}  // namespace

TEST_CASE("B1 cart-pole (N = 100): collocation matches multiple shooting's objective",
          "[collocation][ipopt]") {
  const Solved ms = solve_config("benchmarks/problems/cart_pole.yaml", {});
  REQUIRE(ms.success);
  const Solved hs = solve_config("benchmarks/problems/cart_pole_hs.yaml", {});
  const Solved r3 = solve_config("benchmarks/problems/cart_pole_radau3.yaml", {});
  INFO("ms " << ms.objective << " (" << ms.iterations << " it), hs " << hs.objective << " ("
             << hs.iterations << " it), radau3 " << r3.objective << " (" << r3.iterations
             << " it)");
  REQUIRE(hs.success);
  REQUIRE(r3.success);
  CHECK(hs.n_var == 100 * (4 + 1 + 4) + 4);
  CHECK(hs.n_con == 100 * 2 * 4 + 8);  // + initial_state, final_state rows
  CHECK(r3.n_var == 100 * (4 + 1 + 2 * 4) + 4);
  CHECK(r3.n_con == 100 * 3 * 4 + 8);
  CHECK(hs.objective == Approx(ms.objective).epsilon(1e-3));
  CHECK(r3.objective == Approx(ms.objective).epsilon(1e-3));
}

TEST_CASE("B3 brachistochrone: both methods reach T* = 1.8016", "[collocation][ipopt]") {
  for (const char* opts : {"{method: hermite_simpson}", "{method: radau, degree: 3}"}) {
    INFO(opts);
    const Solved r = solve_config(
        "benchmarks/problems/brachistochrone.yaml",
        {"transcription.plugin=direct_collocation", std::string("transcription.options=") + opts});
    REQUIRE(r.success);
    CHECK(r.T == Approx(1.8016).margin(1e-3));
    CHECK(r.objective == Approx(1.8016).margin(1e-3));
  }
}
#endif
