#include "postcapture/algorithm/section_loads.hpp"

#include <limits>
#include <stdexcept>
#include <string>

#include "algorithm/body_dynamics.hpp"
#include "algorithm/gravity.hpp"
#include "multibody/station.hpp"
#include "postcapture/algorithm/kinematics.hpp"
#include "postcapture/multibody/beam_modes.hpp"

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

SectionStations section_stations(const Model& model, int body, const std::vector<double>& stations) {
  if (!model.finalized) throw std::logic_error("section_stations: model not finalized");
  if (body < 0 || body >= static_cast<int>(model.bodies.size()) || !model.bodies[body].flexible)
    throw std::invalid_argument("section_stations: body " + std::to_string(body) + " is not a beam");
  const Body& b = model.bodies[body];
  SectionStations out;
  out.body = body;
  out.station = stations;
  const double rho = b.beam.mass / b.beam.length;
  const int n = static_cast<int>(model.beams[body].station.size());
  double from = 0.0;
  for (double s : stations) {
    if (!(s >= from && s <= b.beam.length))
      throw std::invalid_argument("section_stations: station " + std::to_string(s) + " m of '" + b.name +
                                  "': expected ascending stations from 0 to its length " +
                                  std::to_string(b.beam.length) + " m");
    out.at.push_back(station_modes(b, s));
    out.mass.emplace_back();
    out.points.emplace_back();
    if (s > from) {
      Eigen::VectorXd x, w;
      gauss_legendre(n, from, s, x, w);
      for (Eigen::Index k = 0; k < x.size(); ++k) {
        out.mass.back().push_back(rho * w[k]);
        out.points.back().push_back(station_modes(b, x[k]));
      }
    }
    from = s;
  }
  return out;
}

std::vector<double> even_stations(double length, int interior) {
  std::vector<double> s;
  for (int k = 0; k <= interior + 1; ++k) s.push_back(length * k / (interior + 1));
  return s;
}

std::vector<SectionLoad> beam_section_loads(const Model& model, Data& data, const VecX& q, const VecX& v,
                                            const VecX& v_dot, const SectionStations& stations) {
  const int body = stations.body;
  const Body& b = model.bodies[body];
  const std::vector<SectionLoad> roots = root_section_loads(model, data, q, v, v_dot);  // and the kinematics
  const FrameState& root = data.body[body];
  const Mat3& rot = root.rotation;
  const Vec3 ax = rot.col(0), big_omega(0.0, model.orbit.rate, 0.0);
  const Vec6 acc = root.jacobian * v_dot + root.bias;  // the root's linear and angular acceleration
  const auto eta_ddot = v_dot.segment(b.idx_modes_v, b.n_modes);
  // The tidal field to first order about the root, as the dynamics sums a beam's points.
  detail::TidalField field{Vec3::Zero(), Mat3::Zero()};
  if (model.orbit.rate != 0.0) field = detail::tidal_field(model.orbit, root.position);
  const bool twisting = detail::slices_twist(b.beam);
  const int nt = b.beam.modes_torsion, it = b.idx_modes_v + b.beam.modes_y + b.beam.modes_z;
  // The load carried past the stretches so far: force, and moment about the root origin.
  Vec3 force = rot * roots[body].force, moment = rot * roots[body].moment;
  double from = 0.0;
  detail::StationKinematics st;
  std::vector<SectionLoad> out;
  for (size_t j = 0; j < stations.station.size(); ++j) {
    // Less the stretch before this station: a point's D'Alembert force m (g - a - 2 W x v).
    for (size_t k = 0; k < stations.points[j].size(); ++k) {
      const StationModes& modes = stations.points[j][k];
      detail::station_kinematics(model, body, modes, q, v, st);
      const Vec3 r = rot * st.position, vel_rel = rot * st.velocity;
      const Vec3 a_rel = rot * (st.sv * eta_ddot + st.accel_bias);
      const Vec3 velocity = root.velocity + root.omega.cross(r) + vel_rel;
      const Vec3 accel = acc.head<3>() + acc.tail<3>().cross(r) + root.omega.cross(root.omega.cross(r)) +
                         2.0 * root.omega.cross(vel_rel) + a_rel;
      const double mass = stations.mass[j][k];
      Vec3 f = mass * (field.acceleration + field.gradient * r - accel - 2.0 * big_omega.cross(velocity));
      Vec3 tau = Vec3::Zero();
      if (b.beam.polar_inertia > 0.0) {  // the slice's rotary inertia about the beam axis (local_bias's terms)
        double twist_rate = 0.0, twist_accel = 0.0;
        for (int i = 0; twisting && i < nt; ++i)
          twist_rate += modes.twist[i] * v[it + i], twist_accel += modes.twist[i] * v_dot[it + i];
        const Vec3 omega = root.omega + ax * twist_rate;
        const Vec3 alpha = acc.tail<3>() + ax * twist_accel + root.omega.cross(ax * twist_rate);
        const Mat3 inertia = (b.beam.polar_inertia * mass * b.beam.length / b.beam.mass) * ax * ax.transpose();
        const Vec3 w_inertial = big_omega + omega;
        const detail::GravityGradient gg = detail::gravity_gradient(model.orbit, root.position + r, inertia);
        f += gg.force;
        tau = gg.torque - inertia * (alpha + big_omega.cross(omega)) - w_inertial.cross(inertia * w_inertial);
      }
      force += f;
      moment += r.cross(f) + tau;
    }
    // Less the bodies mounted on that stretch (what the beam exerts on them).
    const double s = stations.station[j];
    for (size_t c = static_cast<size_t>(body) + 1; c < model.bodies.size(); ++c) {
      const Body& child = model.bodies[c];
      if (child.parent != body || model.welded[c] || !(child.mount.station >= from && child.mount.station < s)) continue;
      const Vec3 fc = data.body[c].rotation * roots[c].force;
      force -= fc;
      moment -= data.body[c].rotation * roots[c].moment + (data.body[c].position - root.position).cross(fc);
    }
    // From the root origin to the section's centre.
    detail::station_kinematics(model, body, stations.at[j], q, v, st);
    const Vec3 centre = rot * st.position;
    out.push_back({rot.transpose() * force, rot.transpose() * (moment - centre.cross(force))});
    from = s;
  }
  return out;
}

}  // namespace postcapture
