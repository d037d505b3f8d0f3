#include "postcapture/algorithm/section_loads.hpp"

#include <limits>
#include <stdexcept>
#include <string>

#include "algorithm/body_dynamics.hpp"
#include "postcapture/algorithm/kinematics.hpp"

namespace postcapture {

std::vector<SectionLoad> root_section_loads(const Model& model, Data& data, const VecX& q, const VecX& v,
                                            const VecX& v_dot) {
  detail::require_finalized(model);
  if (v_dot.size() != model.nv)
    throw std::invalid_argument("v_dot has size " + std::to_string(v_dot.size()) + ", expected nv = " +
                                std::to_string(model.nv));
  forward_kinematics(model, data, q, v);
  const size_t n = model.bodies.size();
  // Each body's own share at its root origin, orbital axes: the top rows of its
  // local equations M_i u_dot_i - c_i (body_dynamics.hpp), u_dot_i = G_i v_dot,
  // which is the wrench from outside its mass that its motion takes.
  std::vector<Vec3> force(n, Vec3::Zero()), moment(n, Vec3::Zero());
  detail::LocalMatrix m;
  detail::LocalVector c, u_dot;
  detail::BodyScratch scratch;
  for (size_t i = 0; i < n; ++i) {
    if (model.welded[i]) continue;
    const Body& b = model.bodies[i];
    detail::body_dynamics(model, data, static_cast<int>(i), q, v, &m, &c, scratch);
    u_dot.resize(6 + b.n_modes);
    u_dot.head<6>() = data.body[i].jacobian * v_dot;
    if (b.n_modes > 0) u_dot.tail(b.n_modes) = v_dot.segment(b.idx_modes_v, b.n_modes);
    const Vec6 w = m.topRows<6>() * u_dot - c.head<6>();
    force[i] = w.head<3>();
    moment[i] = w.tail<3>();
  }
  // Children after parents: summed from the leaves in, each child's moved from its
  // root origin to its parent's.
  // A welded body's own share is in its parent's composite; its children's it passes on.
  for (size_t i = n; i-- > 1;) {
    const int p = model.bodies[i].parent;
    force[p] += force[i];
    moment[p] += moment[i] + (data.body[i].position - data.body[p].position).cross(force[i]);
  }
  std::vector<SectionLoad> loads(n);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (size_t i = 0; i < n; ++i) {
    const Mat3& r = data.body[i].rotation;
    if (model.welded[i]) loads[i] = {Vec3::Constant(nan), Vec3::Constant(nan)};
    else loads[i] = {r.transpose() * force[i], r.transpose() * moment[i]};
  }
  return loads;
}

}  // namespace postcapture
