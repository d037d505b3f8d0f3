#include "postcapture/dynamics.hpp"

#include <stdexcept>

#include "elements.hpp"
#include "gravity.hpp"
#include "postcapture/kinematics.hpp"

namespace postcapture {

namespace {

using detail::Element;
using detail::LocalMatrix;
using detail::LocalVector;

void local_mass(const Element& e, LocalMatrix& m) {
  const auto lv = e.local.topRows<3>();
  m.noalias() += e.mass * lv.transpose() * lv;
  if (e.rotates) {
    const auto lw = e.local.bottomRows<3>();
    m.noalias() += lw.transpose() * (e.inertia * lw);
  }
}

// Kane's method: generalized active minus inertia forces of one element, with the
// inertial acceleration a_rel + 2 W x v_rel (the centrifugal and gravity parts are
// the tidal field) and the angular acceleration alpha_rel + W x omega_rel.
void local_bias(const Model& model, const Element& e, LocalVector& c) {
  const Vec3 big_omega(0.0, model.orbit.rate, 0.0);
  Vec3 force = e.mass * (detail::tidal_acceleration(model.orbit, e.position) - e.bias.head<3>() -
                         2.0 * big_omega.cross(e.velocity));
  c.noalias() += e.local.topRows<3>().transpose() * force;
  if (e.rotates) {
    const Vec3 w_inertial = big_omega + e.omega;
    const detail::GravityGradient gg = detail::gravity_gradient(model.orbit, e.position, e.inertia);
    const Vec3 moment = gg.torque - e.inertia * (e.bias.tail<3>() + big_omega.cross(e.omega)) -
                        w_inertial.cross(e.inertia * w_inertial);
    c.noalias() += e.local.topRows<3>().transpose() * gg.force + e.local.bottomRows<3>().transpose() * moment;
  }
}

// Maps a body's local sums to v: u = G v with G = [root Jacobian; mode selection].
void assemble(const Body& b, const FrameState& root, const LocalMatrix* ml, const LocalVector* cl, MatX* m, VecX* c) {
  const int nm = b.n_modes, iv = b.idx_modes_v;
  const auto& j = root.jacobian;
  if (m) {
    m->noalias() += j.transpose() * (ml->topLeftCorner<6, 6>() * j);
    if (nm > 0) {
      m->middleCols(iv, nm).noalias() += j.transpose() * ml->topRightCorner(6, nm);
      m->middleRows(iv, nm).noalias() += ml->bottomLeftCorner(nm, 6) * j;
      m->block(iv, iv, nm, nm) += ml->bottomRightCorner(nm, nm);
    }
  }
  if (c) {
    c->noalias() += j.transpose() * cl->head<6>();
    if (nm > 0) c->segment(iv, nm) += cl->tail(nm);
  }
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

// One pass over the elements filling M and/or c (either may be null).
void evaluate(const Model& model, Data& data, const VecX& q, const VecX& v, MatX* m, VecX* c) {
  require_finalized(model);
  forward_kinematics(model, data, q, v);
  if (m) m->setZero();
  if (c) c->setZero();
  LocalMatrix ml;
  LocalVector cl;
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& b = model.bodies[i];
    const int n = 6 + b.n_modes;
    ml.setZero(n, n);
    cl.setZero(n);
    detail::body_elements(model, data, static_cast<int>(i), q, v, [&](const Element& e) {
      if (m) local_mass(e, ml);
      if (c) local_bias(model, e, cl);
    });
    assemble(b, data.body[i], &ml, &cl, m, c);
  }
  if (c) add_elastic_forces(model, q, v, *c);
}

}  // namespace

const MatX& mass_matrix(const Model& model, Data& data, const VecX& q) {
  evaluate(model, data, q, data.zero_velocity, &data.mass_matrix, nullptr);
  return data.mass_matrix;
}

const VecX& bias_force(const Model& model, Data& data, const VecX& q, const VecX& v) {
  evaluate(model, data, q, v, nullptr, &data.bias_force);
  return data.bias_force;
}

void mass_matrix_and_bias(const Model& model, Data& data, const VecX& q, const VecX& v) {
  evaluate(model, data, q, v, &data.mass_matrix, &data.bias_force);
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
