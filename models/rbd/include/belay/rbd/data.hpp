// belay::rbd::Data<Scalar> — preallocated workspace and results of the algorithms.
//
// One Data per Model and per thread. It caches the model's constants cast to
// Scalar (placements, inertias, axes, gravity), so the algorithms never mix
// double and Scalar and never allocate. Entries indexed by joint have
// model.njoints() elements (index 0 = universe); by frame, model.nframes().
#pragma once

#include <vector>

#include "belay/rbd/model.hpp"
#include "belay/rbd/spatial.hpp"

namespace belay::rbd {

template <typename Scalar>
struct Data {
  using S = Scalar;

  explicit Data(const Model& model);

  // ---- model constants, cast to Scalar ----
  std::vector<SE3<S>> joint_placement;  // per joint: placement in the parent joint
  std::vector<Inertia<S>> inertia;      // per joint: attached bodies, joint frame
  std::vector<Vector3<S>> axis;         // per joint: unit axis
  std::vector<SE3<S>> frame_placement;  // per frame: placement in its parent joint
  Motion<S> minus_gravity;              // [-g; 0]
  Vector3<S> gravity;                   // g

  // ---- kinematics (forward_kinematics) ----
  std::vector<SE3<S>> liMi;  // joint i in its parent joint
  std::vector<SE3<S>> oMi;   // joint i in the world
  std::vector<SE3<S>> oMf;   // frame placements in the world (update_frame_placements)
  std::vector<Motion<S>> v;  // spatial velocity of joint i, local frame
  std::vector<Motion<S>> a;  // spatial acceleration of joint i, local frame (no gravity)

  // ---- dynamics ----
  std::vector<Motion<S>> a_gf;   // RNEA: acceleration including -gravity, local
  std::vector<Force<S>> f;       // RNEA: joint wrenches, local
  std::vector<Inertia<S>> Ycrb;  // CRBA: composite inertias, local
  VectorX<S> tau;                // rnea
  VectorX<S> nle;                // nonlinear_effects
  VectorX<S> g;                  // generalized_gravity
  MatrixX<S> M;                  // crba (full symmetric)
  Matrix6X<S> J;                 // compute_joint_jacobians (WORLD, 6 x nv)

  // ---- centre of mass and energy ----
  Vector3<S> com = Vector3<S>::Zero();
  S mass = S(0);
  Eigen::Matrix<S, 3, Eigen::Dynamic> Jcom;  // jacobian_center_of_mass (3 x nv)
  S kinetic_energy = S(0);
  S potential_energy = S(0);
};

template <typename Scalar>
Data<Scalar>::Data(const Model& model) {
  const std::size_t nj = model.njoints(), nf = model.nframes();
  joint_placement.resize(nj);
  inertia.resize(nj);
  axis.resize(nj);
  for (std::size_t i = 0; i < nj; ++i) {
    const Joint& jt = model.joint(i);
    joint_placement[i] = jt.placement.template cast<S>();
    inertia[i] = jt.inertia.template cast<S>();
    axis[i] = jt.axis.template cast<S>();
  }
  frame_placement.resize(nf);
  for (std::size_t k = 0; k < nf; ++k)
    frame_placement[k] = model.frame(k).placement.template cast<S>();
  gravity = model.gravity().template cast<S>();
  minus_gravity = stack<S>(-gravity, Vector3<S>::Zero());

  liMi.resize(nj);
  oMi.resize(nj);
  oMf.resize(nf);
  v.assign(nj, Motion<S>::Zero());
  a.assign(nj, Motion<S>::Zero());
  a_gf.assign(nj, Motion<S>::Zero());
  f.assign(nj, Force<S>::Zero());
  Ycrb.resize(nj);
  const int nv = model.nv();
  tau = VectorX<S>::Zero(nv);
  nle = VectorX<S>::Zero(nv);
  g = VectorX<S>::Zero(nv);
  M = MatrixX<S>::Zero(nv, nv);
  J = Matrix6X<S>::Zero(6, nv);
  Jcom = Eigen::Matrix<S, 3, Eigen::Dynamic>::Zero(3, nv);
}

}  // namespace belay::rbd
