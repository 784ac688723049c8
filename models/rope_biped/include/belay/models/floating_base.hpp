// belay::models::FloatingBase — a floating-base robot from a URDF whose full inverse dynamics
// enter the OCP as constraints (the formulation of the rope-assisted rappelling paper,
// docs/rope_biped.md §2-§4), usable for any URDF with a free-flyer root and point contacts. The
// "rope_biped" model plugin is this class with the bundled rope-biped URDF and its three contacts;
// "floating_base" is the same for a URDF given in the config.
//
// Variables (names are vector bases, see ocp::VariableSet):
//   states    q[0..nq-1], v[0..nv-1]  (Pinocchio layout: q = [base position, quaternion x y z w,
//             joints], v = [base linear and angular velocity in the LOCAL base frame, joints])
//   controls  a[0..nv-1] (the derivative of v), then F_<contact>[0..2] for each contact: a 3-D
//             force in world axes applied at the contact frame's origin, no moment.
//   The per-interval dt is the horizon's (appended by the problem).
//
// Dynamics: a double integrator (v' = a) with the configuration rate of docs/rope_biped.md §2:
//   p' = R(rho) v_lin,  rho' = rho (x) (omega/2, 0),  joints' = v_joints
// where R is built from the raw quaternion (no renormalisation, as the paper's code). The forces
// do not enter the ODE; they act through the inverse-dynamics residual (docs/rope_biped.md §4.2)
//   tau(q, v, a, F) = RNEA(q, v, a) - sum_c J_c(q)^T F_c
// with J_c the linear rows of the LOCAL_WORLD_ALIGNED Jacobian of contact c's frame, which the
// terms of contact_terms.hpp constrain (under-actuation, torque bounds, contacts).
//
// Option normalize_quaternion evaluates kinematics and dynamics at rho/|rho| (the ODE still
// integrates the raw 4 numbers): an improvement over the paper formulation, off by default.
// Option integration: lie_group makes the model step its intervals itself (discrete_step) on
// the configuration's Lie group: with a held constant over the interval,
//   v_{k+1} = v_k + h a,   q_{k+1} = integrate(q_k, h (v_k + h a / 2))
// (models/rbd's exponential map, exact for the free-flyer when the body velocity keeps its
// direction), so the quaternion stays on the unit sphere; the default, quaternion_ode, leaves the
// stepping to the integrator on the ODE above (the paper's RK4).
//
// Option orientation: mrp replaces the quaternion state q[3..6] by three numbers r[0..2], a chart
// of SO(3) without the unit-norm direction that the 4 raw numbers carry (issue 19's "quaternion in
// its tangent space"): r = 4 sigma with sigma the modified Rodrigues parameters of the base
// orientation, r = 4 tan(phi/4) e for a rotation by phi about the unit axis e, so that r equals
// the rotation vector phi e up to O(phi^3). The chart is rational (no division by |r|, smooth at
// r = 0), covers every orientation but the full turn, and gives
//   rho = (2 sigma, 1 - |sigma|^2) / (1 + |sigma|^2),
//   r'  = [(1 - |sigma|^2) I + 2 [sigma]x + 2 sigma sigma'] omega    (omega: local, as v[3..5]).
// The states are then q[0..2], r[0..2], q[7..nq-1], v: one fewer, the joints keep their names.
// Kinematics and dynamics use rho(r), a unit quaternion at every r.
//
// Quantities (ocp::Model::quantity, for terms, expressions and results): "tau" (nv; needs
// controls), "com" (3), "base_quaternion" (4, x y z w: the state's q[3..6], or rho(r)), and for
// each named point P (contacts and extra points): "P_position" and "P_velocity" (3, world axes, at
// the frame's origin).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "belay/config/options.hpp"
#include "belay/config/schema.hpp"
#include "belay/ocp/model.hpp"
#include "belay/rbd/model.hpp"
#include "belay/sym/expr.hpp"

namespace belay::models {

using Vector3X = Eigen::Matrix<sym::Expr, 3, 1>;

// A named frame of the robot (a contact or a point of interest): name ("left_foot") and URDF frame
// (link or joint) name.
using NamedPoint = ocp::NamedFrame;

class FloatingBase : public ocp::Model {
 public:
  struct Settings {
    std::string name = "floating_base";
    std::string urdf_file;  // a path, or
    std::string urdf_xml;   // the document itself (urdf_file then only names it in messages)
    std::vector<NamedPoint> contacts;  // each adds a force control F_<name>
    std::vector<NamedPoint> points;    // extra points with _position/_velocity quantities
    bool normalize_quaternion = false;
    bool lie_group = false;  // integration: lie_group
    bool mrp = false;        // orientation: mrp
  };
  // Throws rbd::ModelError for a bad URDF, std::invalid_argument for an unknown frame, a duplicate
  // name or a URDF without a free-flyer root.
  explicit FloatingBase(Settings settings);

  // The options of the "floating_base" plugin (urdf, contacts, points, normalize_quaternion,
  // integration, orientation).
  static config::Schema schema();
  // From validated options; errors located at the option. `defaults` supplies what the options
  // leave out (the rope_biped plugin's bundled URDF and contacts).
  FloatingBase(const config::Options& options, const Settings& defaults);
  explicit FloatingBase(const config::Options& options) : FloatingBase(options, Settings{}) {}

  // ---- ocp::Model ----
  std::string name() const override { return settings_.name; }
  ocp::VariableSet states() const override;
  ocp::VariableSet controls() const override;
  sym::VectorX dynamics(const sym::VectorX& x, const sym::VectorX& u) const override;
  bool has_discrete_step() const override { return settings_.lie_group; }
  std::optional<sym::VectorX> discrete_step(const sym::VectorX& x, const sym::VectorX& u,
                                            const sym::Expr& h) const override;
  std::vector<std::string> quantities() const override;
  sym::VectorX quantity(std::string_view name, const sym::VectorX& x,
                        const sym::VectorX& u) const override;
  // The URDF (its text, read again if given as a file), the contacts and points, a rope from the
  // point "master_point" to the point "anchor" (else to the contact "rope") when there are both,
  // and q[0..2] base position, q[3..6] quaternion, q[7..nq-1] joints.
  std::optional<ocp::ModelVisual> visual() const override;

  // ---- what terms use ----
  const rbd::Model& rbd() const { return *rbd_; }
  const Settings& settings() const { return settings_; }
  // The configuration's share of the state: the URDF's nq, or nq - 1 with orientation: mrp.
  int nq() const;
  int nv() const;
  int nx() const { return nq() + nv(); }
  // The state's configuration part (nq()) of a configuration in the URDF's layout (rbd().nq():
  // base position, unit quaternion x y z w, joints); throws std::invalid_argument on a wrong size
  // or, with orientation: mrp, a quaternion that is not unit to 1e-6 or a full turn (w = -1).
  Eigen::VectorXd state_configuration(const Eigen::VectorXd& q) const;
  // The configuration in the URDF's layout at a state (rho(r) with orientation: mrp; rho/|rho|
  // with normalize_quaternion), as kinematics and dynamics see it.
  sym::VectorX kinematic_q(const sym::VectorX& x) const;
  int nu() const { return nv() + 3 * static_cast<int>(settings_.contacts.size()); }
  // The inverse-dynamics residual tau(q, v, a, F) at a stage (x, u).
  sym::VectorX tau(const sym::VectorX& x, const sym::VectorX& u) const;
  // World position / LOCAL_WORLD_ALIGNED linear velocity of a point (contact or extra point, or
  // any URDF frame name). Throws std::invalid_argument listing the names for an unknown one.
  Vector3X position(std::string_view point, const sym::VectorX& x) const;
  Vector3X velocity(std::string_view point, const sym::VectorX& x) const;
  // The world rotation of a point's frame (columns: its axes in world coordinates).
  Eigen::Matrix<sym::Expr, 3, 3> rotation(std::string_view point, const sym::VectorX& x) const;
  // The force of a contact, u[first..first+2]; index of that first component in u.
  Vector3X force(std::string_view contact, const sym::VectorX& u) const;
  int force_index(std::string_view contact) const;
  // The v index of a one-DoF joint; throws listing the joints.
  int v_index(std::string_view joint) const;
  // v indices of the passive DoF (the free-flyer's 6, and joints whose URDF effort limit is 0)
  // and of the actuated ones (all others), increasing.
  std::vector<int> passive() const;
  std::vector<int> actuated() const;
  // Name of the joint of a v index ("root_joint[3]" for the free-flyer's).
  std::string v_name(int index) const;

 private:
  std::string frame_of(std::string_view point) const;

  Settings settings_;
  std::shared_ptr<const rbd::Model> rbd_;
};

// The rope-biped of the paper (docs/rope_biped.md §3), the "rope_biped" model plugin: a
// FloatingBase with rope_biped_settings() unless the options say otherwise.
class RopeBiped : public FloatingBase {
 public:
  RopeBiped();
  explicit RopeBiped(const config::Options& options);
  static config::Schema schema() { return FloatingBase::schema(); }
};

// The rope-biped of the paper (docs/rope_biped.md §3): the bundled URDF
// (models/rope_biped/urdf/rope_biped.urdf), contacts left (left_foot), right (right_foot) and rope
// (rope_anchor), points anchor, master_point and base.
FloatingBase::Settings rope_biped_settings();
// One-line doc of the model plugins ("rope_biped", "floating_base").
const char* model_doc(std::string_view plugin);
// The bundled rope-biped URDF document.
const std::string& rope_biped_urdf();

}  // namespace belay::models
