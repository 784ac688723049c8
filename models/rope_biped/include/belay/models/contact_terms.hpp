// belay::models contact terms — the constraints that make a FloatingBase robot's inverse dynamics
// and contacts part of an OCP (the rappelling paper's eqs. 6-17, 22-23, 29; docs/rope_biped.md
// §5). One "term" plugin each, with the plugin's name:
//
//   underactuation  tau[j] = 0 for the passive DoF (default: the free-flyer and every joint whose
//                   URDF effort limit is 0)                                   (eq. 6a / 22)
//   torque_bounds   lower <= tau[j] <= upper for actuated joints (default: all of them, within
//                   their URDF effort limits)                                 (eq. 6b / 23)
//   rope_pull_only  -limit <= tau[rope] <= 0: the rope can only pull          (eq. 9)
//   point_fixed     p(point) = position (or the point's position at a given q): the rope anchor
//                   does not move                                             (eq. 7)
//   contact_surface a point on the plane n.p + d = 0; surface gap adds
//                   0 <= eps (z - z_lo)(z - z_hi) <= gap_upper (no footing inside the gap)
//                                                                             (eqs. 10-12, 29)
//   no_slip         the point's world velocity is 0                           (eq. 13)
//   friction_cone   the contact force inside the linearised friction pyramid, with the paper
//                   code's lower caps                                         (eqs. 16-17)
//   no_force        the contact force is 0 (flight)
//   workspace_box   lower <= R_base^T (p(point) - p(base)) <= upper (foot work space)
//
// Terms act where placed ("at", e.g. action:L,D for a left-foot stance); those reading controls
// (forces, tau) are never placed on the final node. They need a FloatingBase model and report
// anything else (another model, an unknown contact, point or joint) as a config error at the
// option.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "belay/models/floating_base.hpp"
#include "belay/ocp/options.hpp"
#include "belay/ocp/term_base.hpp"

namespace belay::models {

// One-line doc of each term plugin, by plugin name.
const char* contact_term_doc(std::string_view plugin);

// The FloatingBase of a stage; a config error at `options` (no key) if the model is another one.
const FloatingBase& floating_base_of(const ocp::Stage& stage, const config::Options& options);

// underactuation / torque_bounds / rope_pull_only: rows of tau.
class TorqueRows : public ocp::TermBase {
 public:
  enum class Kind { underactuation, bounds, pull_only };
  TorqueRows(Kind kind, const config::Options& options);
  static config::Schema schema(Kind kind);
  ocp::TermOutput build(const ocp::Stage& stage) const override;

 private:
  Kind kind_;
};
struct Underactuation : TorqueRows {
  explicit Underactuation(const config::Options& o) : TorqueRows(Kind::underactuation, o) {}
  static config::Schema schema() { return TorqueRows::schema(Kind::underactuation); }
};
struct TorqueBounds : TorqueRows {
  explicit TorqueBounds(const config::Options& o) : TorqueRows(Kind::bounds, o) {}
  static config::Schema schema() { return TorqueRows::schema(Kind::bounds); }
};
struct RopePullOnly : TorqueRows {
  explicit RopePullOnly(const config::Options& o) : TorqueRows(Kind::pull_only, o) {}
  static config::Schema schema() { return TorqueRows::schema(Kind::pull_only); }
};

class PointFixed : public ocp::TermBase {
 public:
  explicit PointFixed(const config::Options& options);
  static config::Schema schema();
  ocp::TermOutput build(const ocp::Stage& stage) const override;
};

class ContactSurface : public ocp::TermBase {
 public:
  explicit ContactSurface(const config::Options& options);
  static config::Schema schema();
  ocp::TermOutput build(const ocp::Stage& stage) const override;
  // The plane with a unit normal (n / |n|, d / |n|), and the gap of surface gap.
  std::optional<ocp::Surface> surface() const override;

 private:
  std::array<double, 3> normal_{};
  double offset_ = 0;
  bool gap_ = false;
};

// The contact point's world velocity is 0: all 3 components (the paper's rows), or only the 2
// tangential ones or the 1 along the surface normal. Where contact_surface already holds the point
// on the plane at consecutive nodes, the normal component is implied there up to O(dt^2) (the
// integrator moves the point by dt v + dt^2 a / 2), so imposing it at every node too makes the
// equality Jacobian singular to about 1e-9 (docs/rappelling.md); imposing it at touch-down only
// (placement action:NAME:first) keeps touch-down without impact.
class NoSlip : public ocp::TermBase {
 public:
  explicit NoSlip(const config::Options& options);
  static config::Schema schema();
  ocp::TermOutput build(const ocp::Stage& stage) const override;

 private:
  std::vector<std::array<double, 3>> directions_;  // empty: the 3 world axes
};

// The pyramid in the contact frame (t, b = n x t, n) with n the inward normal (the direction the
// surface pushes): f = (F.t, F.b, F.n) and
//   [f_t - m f_n, -f_t - m f_n, f_b - m f_n, -f_b - m f_n, -f_n] in [lower, 0] (last: -F_thr),
// m = mu * sqrt(2)/2 (pyramid inner, the paper's) or mu (outer).
class FrictionCone : public ocp::TermBase {
 public:
  explicit FrictionCone(const config::Options& options);
  static config::Schema schema();
  ocp::TermOutput build(const ocp::Stage& stage) const override;

 private:
  std::array<double, 3> n_{}, t_{}, b_{};
  double m_ = 0, f_thr_ = 0, lower_ = 0;
};

class NoForce : public ocp::TermBase {
 public:
  explicit NoForce(const config::Options& options);
  static config::Schema schema();
  ocp::TermOutput build(const ocp::Stage& stage) const override;
};

class WorkspaceBox : public ocp::TermBase {
 public:
  explicit WorkspaceBox(const config::Options& options);
  static config::Schema schema();
  ocp::TermOutput build(const ocp::Stage& stage) const override;
};

}  // namespace belay::models
