#include "postcapture/energy.hpp"

#include "elements.hpp"
#include "gravity.hpp"
#include "postcapture/kinematics.hpp"

namespace postcapture {

Energies energies(const Model& model, Data& data, const VecX& q, const VecX& v) {
  check_state(model, q, v);
  forward_kinematics(model, data, q, v);
  Energies e;
  const Vec3 big_omega(0.0, model.orbit.rate, 0.0);
  detail::for_each_element(model, data, q, v, [&](const detail::Element& el) {
    const FrameState& f = *el.frame;
    e.kinetic += 0.5 * el.mass * f.velocity.squaredNorm();
    e.gravitational += el.mass * detail::tidal_potential(model.orbit, f.position);
    if (el.rotates) {
      e.kinetic += 0.5 * f.omega.dot(el.inertia * f.omega);
      // The rotational part of the centrifugal potential, -1/2 W^T I W.
      e.gravitational += detail::gravity_gradient(model.orbit, f.position, el.inertia).potential -
                         0.5 * big_omega.dot(el.inertia * big_omega);
    }
  });
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& b = model.bodies[i];
    if (!b.flexible) continue;
    const auto eta = q.segment(b.idx_modes_q, b.n_modes);
    e.elastic += 0.5 * eta.dot(model.beams[i].stiffness * eta);
  }
  e.jacobi = e.kinetic + e.elastic + e.gravitational;
  return e;
}

Momentum momentum(const Model& model, Data& data, const VecX& q, const VecX& v) {
  check_state(model, q, v);
  forward_kinematics(model, data, q, v);
  Momentum h;
  detail::for_each_element(model, data, q, v, [&](const detail::Element& el) {
    const FrameState& f = *el.frame;
    const Vec3 p = el.mass * f.velocity;
    h.linear += p;
    h.angular += f.position.cross(p);
    if (el.rotates) h.angular += el.inertia * f.omega;
  });
  return h;
}

}  // namespace postcapture
