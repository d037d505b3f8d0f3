#include "postcapture/dynamics.hpp"

#include <stdexcept>

#include "elements.hpp"
#include "gravity.hpp"
#include "postcapture/kinematics.hpp"

namespace postcapture {

namespace {

void accumulate_mass(const detail::Element& el, MatX& m) {
  const auto jv = el.frame->jacobian.topRows<3>();
  m.noalias() += el.mass * jv.transpose() * jv;
  if (el.rotates) {
    const auto jw = el.frame->jacobian.bottomRows<3>();
    m.noalias() += jw.transpose() * (el.inertia * jw);
  }
}

// Kane's method: generalized active minus inertia forces of one element, with the
// inertial acceleration a_rel + 2 W x v_rel (the centrifugal and gravity parts are
// the tidal field) and the angular acceleration alpha_rel + W x omega_rel.
void accumulate_bias(const Model& model, const detail::Element& el, VecX& c) {
  const FrameState& f = *el.frame;
  const Vec3 big_omega(0.0, model.orbit.rate, 0.0);
  Vec3 force = el.mass * (detail::tidal_acceleration(model.orbit, f.position) - f.bias.head<3>() -
                          2.0 * big_omega.cross(f.velocity));
  Vec3 moment = Vec3::Zero();
  if (el.rotates) {
    const Vec3 w_inertial = big_omega + f.omega;
    moment = -el.inertia * (f.bias.tail<3>() + big_omega.cross(f.omega)) -
             w_inertial.cross(el.inertia * w_inertial);
    const detail::GravityGradient gg = detail::gravity_gradient(model.orbit, f.position, el.inertia);
    force += gg.force;
    moment += gg.torque;
  }
  c.noalias() += f.jacobian.topRows<3>().transpose() * force;
  if (el.rotates) c.noalias() += f.jacobian.bottomRows<3>().transpose() * moment;
}

void add_elastic_forces(const Model& model, const VecX& q, const VecX& v, VecX& c) {
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& b = model.bodies[i];
    if (!b.flexible) continue;
    const BeamDiscretization& d = model.beams[i];
    c.segment(b.idx_modes_v, b.n_modes).noalias() -=
        d.stiffness * q.segment(b.idx_modes_q, b.n_modes) + d.damping * v.segment(b.idx_modes_v, b.n_modes);
  }
}

void require_finalized(const Model& model) {
  if (!model.finalized) throw std::logic_error("model not finalized: call finalize(model) first");
}

}  // namespace

const MatX& mass_matrix(const Model& model, Data& data, const VecX& q) {
  require_finalized(model);
  const VecX v = VecX::Zero(model.nv);
  forward_kinematics(model, data, q, v);
  data.mass_matrix.setZero();
  detail::for_each_element(model, data, q, v, [&](const detail::Element& el) { accumulate_mass(el, data.mass_matrix); });
  return data.mass_matrix;
}

const VecX& bias_force(const Model& model, Data& data, const VecX& q, const VecX& v) {
  require_finalized(model);
  forward_kinematics(model, data, q, v);
  data.bias_force.setZero();
  detail::for_each_element(model, data, q, v, [&](const detail::Element& el) { accumulate_bias(model, el, data.bias_force); });
  add_elastic_forces(model, q, v, data.bias_force);
  return data.bias_force;
}

void mass_matrix_and_bias(const Model& model, Data& data, const VecX& q, const VecX& v) {
  require_finalized(model);
  forward_kinematics(model, data, q, v);
  data.mass_matrix.setZero();
  data.bias_force.setZero();
  detail::for_each_element(model, data, q, v, [&](const detail::Element& el) {
    accumulate_mass(el, data.mass_matrix);
    accumulate_bias(model, el, data.bias_force);
  });
  add_elastic_forces(model, q, v, data.bias_force);
}

const VecX& forward_dynamics(const Model& model, Data& data, const VecX& q, const VecX& v, const VecX& f) {
  mass_matrix_and_bias(model, data, q, v);
  data.generalized_force = data.bias_force;
  if (f.size() == model.nv) data.generalized_force += f;
  else if (f.size() != 0) throw std::invalid_argument("f has size " + std::to_string(f.size()) + ", expected nv = " + std::to_string(model.nv));
  data.llt.compute(data.mass_matrix);
  if (data.llt.info() != Eigen::Success) throw std::runtime_error("forward_dynamics: mass matrix is not positive definite");
  data.acceleration = data.generalized_force;
  data.llt.solveInPlace(data.acceleration);
  return data.acceleration;
}

}  // namespace postcapture
