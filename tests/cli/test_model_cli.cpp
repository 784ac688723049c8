// `belay model ... --json`: the numbers the command prints, parsed back and checked against
// the rope-biped's reference values (docs/rope_biped.md §3.2, §3.6) and against closed-form
// dynamics of a small pendulum.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

using Catch::Matchers::WithinAbs;
using nlohmann::json;

namespace {

// Runs the belay executable with `args` through the shell; returns stdout, checks exit code 0.
json run_json(const std::string& args, const std::string& env = "") {
  const std::string cmd = env + " '" BELAY_EXE "' " + args;
  INFO("command: " << cmd);
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int status = pclose(p);
  INFO("output: " << out);
  REQUIRE(status == 0);
  return json::parse(out);
}

const std::string data_dir = BELAY_CLI_DATA_DIR;

void check_symmetric(const json& M) {
  for (std::size_t r = 0; r < M.size(); ++r)
    for (std::size_t c = 0; c < M.size(); ++c)
      CHECK(M[r][c].get<double>() == M[c][r].get<double>());
}

}  // namespace

TEST_CASE("belay model rope_biped --json at the nominal posture", "[cli][model]") {
  const std::string q = "0,0,0,0,0,0,1,0.15,0,0.5,0.15,0,0.5,0,0.3,0,0.3";
  const json j = run_json("model rope_biped --json --q " + q + " --frames rope_anchor,left_foot");
  CHECK(j.size() == 13);  // exactly the documented keys
  CHECK(j["nq"] == 17);
  CHECK(j["nv"] == 16);
  CHECK_THAT(j["mass"].get<double>(), WithinAbs(62.0, 1e-12));
  CHECK(j["joints"] ==
        json({"left_leg_x", "left_leg_y", "left_leg_z", "right_leg_x", "right_leg_y", "right_leg_z",
              "rope_ball_x", "rope_ball_y", "rope_ball_z", "rope_extension"}));
  const json& anchor = j["frames"]["rope_anchor"];
  CHECK_THAT(anchor["position"][0].get<double>(), WithinAbs(0.16549, 1e-5));
  CHECK_THAT(anchor["position"][1].get<double>(), WithinAbs(0.0, 1e-5));
  CHECK_THAT(anchor["position"][2].get<double>(), WithinAbs(0.53499, 1e-5));
  const json& foot = j["frames"]["left_foot"]["position"];
  CHECK_THAT(foot[0].get<double>(), WithinAbs(0.15, 1e-12));
  CHECK_THAT(foot[1].get<double>(), WithinAbs(0.15, 1e-12));
  CHECK_THAT(foot[2].get<double>(), WithinAbs(0.0, 1e-12));

  // tau = RNEA(q, 0, 0): the non-zero entries of docs/rope_biped.md §3.6, every other entry zero.
  const json& tau = j["tau"];
  REQUIRE(tau.size() == 16);
  const std::pair<int, double> nonzero[] = {{2, 608.22}, {4, -31.05},  {8, 98.1},
                                            {11, 98.1},  {13, -1.623}, {15, 9.372}};
  std::vector<double> expected(16, 0.0);
  for (const auto& [i, value] : nonzero) expected[i] = value;
  for (int i = 0; i < 16; ++i) {
    INFO("tau[" << i << "]");
    CHECK_THAT(tau[i].get<double>(), WithinAbs(expected[i], 1e-2));
    // v = a = 0: tau = h = g.
    CHECK(tau[i].get<double>() == j["g"][i].get<double>());
    CHECK(tau[i].get<double>() == j["h"][i].get<double>());
  }
  check_symmetric(j["M"]);
  CHECK(j["M"].size() == 16);
  CHECK(anchor["jacobian_local"].size() == 6);
  CHECK(anchor["jacobian_local"][0].size() == 16);
  CHECK(anchor["rotation"].size() == 3);
}

TEST_CASE("belay model: a pendulum with closed-form dynamics", "[cli][model]") {
  // Fixed base; q = (theta, s): arm of mass m1 with its centre a1 along the arm, rotational
  // inertia I1 about the hinge axis y; a slider (m2, I2) at rho2 = L + s along the arm and a
  // tip point mass m3 at rho3 = rho2 + d.
  const double m1 = 1.5, a1 = 0.4, I1 = 0.03, m2 = 0.5, I2 = 0.001, m3 = 0.25, L = 0.8, d = 0.1;
  const double grav = 9.81;
  const double th = 0.3, s = 0.05, dth = 0.7, ds = -0.2, ddth = 0.4, dds = 1.1;
  const json j = run_json(
      "model --urdf " + data_dir +
      "/pendulum.urdf --fixed-base --q 0.3,0.05 --v 0.7,-0.2 --a 0.4,1.1 --frames tip --json");
  const double r2 = L + s, r3 = L + s + d, c = std::cos(th), sn = std::sin(th);
  const double M11 = I1 + m1 * a1 * a1 + I2 + m2 * r2 * r2 + m3 * r3 * r3, M22 = m2 + m3;
  const double first_moment = m1 * a1 + m2 * r2 + m3 * r3;
  const double g1 = grav * first_moment * sn, g2 = -grav * (m2 + m3) * c;
  const double h1 = 2 * (m2 * r2 + m3 * r3) * ds * dth + g1;
  const double h2 = -(m2 * r2 + m3 * r3) * dth * dth + g2;
  const double eps = 1e-12;

  CHECK(j["joints"] == json({"hinge", "slider"}));
  CHECK(j["nq"] == 2);
  CHECK(j["nv"] == 2);
  CHECK_THAT(j["mass"].get<double>(), WithinAbs(m1 + m2 + m3, eps));  // the base is welded
  CHECK_THAT(j["M"][0][0].get<double>(), WithinAbs(M11, eps));
  CHECK_THAT(j["M"][0][1].get<double>(), WithinAbs(0.0, eps));
  CHECK_THAT(j["M"][1][0].get<double>(), WithinAbs(0.0, eps));
  CHECK_THAT(j["M"][1][1].get<double>(), WithinAbs(M22, eps));
  CHECK_THAT(j["g"][0].get<double>(), WithinAbs(g1, eps));
  CHECK_THAT(j["g"][1].get<double>(), WithinAbs(g2, eps));
  CHECK_THAT(j["h"][0].get<double>(), WithinAbs(h1, eps));
  CHECK_THAT(j["h"][1].get<double>(), WithinAbs(h2, eps));
  CHECK_THAT(j["tau"][0].get<double>(), WithinAbs(M11 * ddth + h1, eps));
  CHECK_THAT(j["tau"][1].get<double>(), WithinAbs(M22 * dds + h2, eps));
  // Along the arm e = (-sin, 0, -cos); d e / d theta = (-cos, 0, sin).
  const double com = first_moment / (m1 + m2 + m3);
  CHECK_THAT(j["com"][0].get<double>(), WithinAbs(-com * sn, eps));
  CHECK_THAT(j["com"][1].get<double>(), WithinAbs(0.0, eps));
  CHECK_THAT(j["com"][2].get<double>(), WithinAbs(-com * c, eps));

  const json& tip = j["frames"]["tip"];
  CHECK_THAT(tip["position"][0].get<double>(), WithinAbs(-r3 * sn, eps));
  CHECK_THAT(tip["position"][2].get<double>(), WithinAbs(-r3 * c, eps));
  const double R[3][3] = {{c, 0, sn}, {0, 1, 0}, {-sn, 0, c}};  // rotation about y
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k)
      CHECK_THAT(tip["rotation"][r][k].get<double>(), WithinAbs(R[r][k], eps));
  // Jacobians: columns (theta, s), rows linear xyz then angular xyz.
  const double lwa[6][2] = {{-r3 * c, -sn}, {0, 0}, {r3 * sn, -c}, {0, 0}, {1, 0}, {0, 0}};
  const double local[6][2] = {{-r3, 0}, {0, 0}, {0, -1}, {0, 0}, {1, 0}, {0, 0}};
  for (int r = 0; r < 6; ++r)
    for (int k = 0; k < 2; ++k) {
      INFO("row " << r << " column " << k);
      CHECK_THAT(tip["jacobian_local_world_aligned"][r][k].get<double>(),
                 WithinAbs(lwa[r][k], eps));
      CHECK_THAT(tip["jacobian_local"][r][k].get<double>(), WithinAbs(local[r][k], eps));
    }
}

TEST_CASE("belay model: free-flyer root and BELAY_URDF_PATH", "[cli][model]") {
  // NAME resolved through $BELAY_URDF_PATH; the loader adds the free-flyer root_joint.
  const json j =
      run_json("model pendulum --json", "BELAY_URDF_PATH='/nonexistent:" + data_dir + "'");
  CHECK(j["joints"] == json({"hinge", "slider"}));
  CHECK(j["nq"] == 9);
  CHECK(j["nv"] == 8);
  CHECK_THAT(j["mass"].get<double>(), WithinAbs(4.25, 1e-12));  // the base link now counts
  CHECK(j["q"] == json({0, 0, 0, 0, 0, 0, 1, 0, 0}));           // neutral
  check_symmetric(j["M"]);
  CHECK_THAT(j["M"][0][0].get<double>(), WithinAbs(4.25, 1e-12));
  // At rest in the neutral posture the base carries the weight; the hanging arm needs no torque.
  CHECK_THAT(j["tau"][2].get<double>(), WithinAbs(4.25 * 9.81, 1e-12));
  CHECK_THAT(j["tau"][6].get<double>(), WithinAbs(0.0, 1e-12));
  CHECK_THAT(j["tau"][7].get<double>(), WithinAbs(-0.75 * 9.81, 1e-12));
}
