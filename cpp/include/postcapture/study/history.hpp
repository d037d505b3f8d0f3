// Time histories of the engineering outputs along a trajectory.
#pragma once

#include <vector>

#include "postcapture/solver/integrate.hpp"
#include "postcapture/multibody/model.hpp"

namespace postcapture {

struct History {
  VecX kinetic, elastic, gravitational, jacobi;      // J, per output time
  MatX linear_momentum, angular_momentum;            // N x 3
  MatX attitude;                                     // N x 3: base pitch, roll, yaw (rad)
  std::vector<int> flexible_bodies;                  // body indices, in model order
  std::vector<MatX> tip_deflection, root_moment;     // per flexible body, N x 3
};

History derive_history(const Model& model, const Trajectory& trajectory);

}  // namespace postcapture
