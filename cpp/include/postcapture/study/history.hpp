// Time histories of the engineering outputs along a trajectory.
#pragma once

#include <vector>

#include "postcapture/solver/integrate.hpp"
#include "postcapture/study/beam_loads.hpp"
#include "postcapture/multibody/model.hpp"

namespace postcapture {

struct History {
  VecX kinetic, elastic, gravitational, jacobi;      // J, per output time
  MatX linear_momentum, angular_momentum;            // N x 3
  MatX attitude;                                     // N x 3: base pitch, roll, yaw (rad)
  std::vector<int> flexible_bodies;                  // body indices, in model order
  std::vector<MatX> tip_deflection, root_moment;     // per flexible body, N x 3 (root_moment: modal EI w''(0))
  // Per flexible body, by force summation (section_loads.hpp) at the solved
  // accelerations: the root section's loads, N x 6 -- axial force (positive in
  // tension), shear along y and along z (of the inboard part on the outboard), N;
  // torsion, bending moment toward y and toward z, N m, signed as the modal GJ
  // phi'(0) and EI w''(0) of root_moment --, and over the stations the largest
  // bending moment, hypot of the two, N m, and its station, m, N x 2.
  std::vector<MatX> section_root, span_peak;
};

// The histories of a trajectory; `applied` (N x nv, or empty for none) holds the
// generalized forces applied at the output times, which the accelerations of the
// section loads need.
History derive_history(const Model& model, const Trajectory& trajectory, const MatX& applied = MatX());

}  // namespace postcapture
