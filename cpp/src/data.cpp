#include "postcapture/data.hpp"

#include <stdexcept>

namespace postcapture {

Data::Data(const Model& model) {
  if (!model.finalized) throw std::logic_error("Data: model not finalized: call finalize(model) first");
  body.resize(model.bodies.size());
  for (FrameState& f : body) f.resize(model.nv);
  scratch.resize(model.nv);
  mass_matrix.setZero(model.nv, model.nv);
  cholesky.setZero(model.nv, model.nv);
  bias_force.setZero(model.nv);
  acceleration.setZero(model.nv);
  generalized_force.setZero(model.nv);
  zero_velocity.setZero(model.nv);
}

}  // namespace postcapture
