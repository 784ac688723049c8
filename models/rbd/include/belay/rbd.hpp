// belay::rbd — rigid-body dynamics templated on the scalar (double or sym::Expr).
// See rbd/model.hpp (Model, joints, frames), rbd/data.hpp (Data<Scalar>),
// rbd/algorithms.hpp (kinematics, Jacobians, RNEA, CRBA, CoM, energy),
// rbd/configuration.hpp (integrate, difference, neutral, random) and
// rbd/urdf.hpp (URDF loading, joint-order rule).
#pragma once

#include "belay/rbd/algorithms.hpp"
#include "belay/rbd/configuration.hpp"
#include "belay/rbd/data.hpp"
#include "belay/rbd/model.hpp"
#include "belay/rbd/spatial.hpp"
#include "belay/rbd/urdf.hpp"
