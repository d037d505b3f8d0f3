#include "postcapture/multibody/data.hpp"

#include <stdexcept>

namespace postcapture {

Data::Data(const Model& model) {
  if (!model.finalized) throw std::logic_error("Data: model not finalized: call finalize(model) first");
  body.resize(model.bodies.size());
  for (FrameState& f : body) f.resize(model.nv);
  scratch.resize(model.nv);
  mount_modes.resize(model.bodies.size());
  joint_axis.assign(model.bodies.size(), Vec3::Zero());
  articulated.resize(model.bodies.size());
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& b = model.bodies[i];
    const int n = 6 + b.n_modes, nw = b.nv_joint + b.n_modes;
    mount_modes[i].setZero(6, b.parent < 0 ? 0 : model.bodies[b.parent].n_modes);
    ArticulatedBody& a = articulated[i];
    a.inertia.setZero(n, n);
    a.bias.setZero(n);
    a.factor.setZero(nw, nw);
    a.projection.setZero(6, nw);
    a.joint_force.setZero(nw);
    a.acceleration.setZero(n);
  }
  mass_matrix.setZero(model.nv, model.nv);
  cholesky.setZero(model.nv, model.nv);
  bias_force.setZero(model.nv);
  acceleration.setZero(model.nv);
  generalized_force.setZero(model.nv);
  zero_velocity.setZero(model.nv);
}

}  // namespace postcapture
