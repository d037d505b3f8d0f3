#include "postcapture/algorithm/section_loads.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "algorithm/body_dynamics.hpp"
#include "algorithm/gravity.hpp"
#include "spatial/spatial.hpp"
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
  // root origin to its parent's (a welded body's own share is in its parent's
  // composite; its children's it passes on).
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

std::array<double, 6> section_resultants(const SectionLoad& l) {
  return {-l.force.x(), l.force.y(), l.force.z(), -l.moment.x(), -l.moment.z(), l.moment.y()};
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
  // A stretch takes the beam's Gauss points in proportion to its length and three
  // more: its mode shapes vary no faster than the whole beam's (the loads then
  // meet the dynamics' beam integrals to round-off: SectionLoads tests).
  const int n = static_cast<int>(model.beams[body].station.size());
  double from = 0.0;
  for (double s : stations) {
    if (!(s >= from && s <= b.beam.length)) {
      std::ostringstream os;
      os << "section_stations: station " << s << " m of '" << b.name
         << "': expected ascending stations from 0 to its length " << b.beam.length << " m";
      throw std::invalid_argument(os.str());
    }
    out.at.push_back(station_modes(b, s));
    out.mass.emplace_back();
    out.points.emplace_back();
    if (s > from) {
      Eigen::VectorXd x, w;
      gauss_legendre(static_cast<int>(std::ceil(n * (s - from) / b.beam.length)) + 3, from, s, x, w);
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
  const std::vector<SectionLoad> roots = root_section_loads(model, data, q, v, v_dot);
  return beam_section_loads(model, data, q, v, v_dot, roots, stations);
}

namespace {

// A point of a beam in its root frame at (q, v, v_dot): place s = (x + u, w_y, w_z),
// rate and acceleration relative to the root (u the foreshortening, with
// geometric stiffening).
struct PointMotion {
  Vec3 place, rate, accel;
};

// The amplitudes' three sums of a few modes: phi . eta, phi . eta_dot, phi . eta_ddot.
Vec3 modal_sums(const VecX& phi, const double* eta, const double* rate, const double* accel) {
  Vec3 out = Vec3::Zero();
  for (Eigen::Index i = 0; i < phi.size(); ++i) out += phi[i] * Vec3(eta[i], rate[i], accel[i]);
  return out;
}

// The foreshortening's -1/2 e^T h e, its rate and acceleration, for one plane.
Vec3 foreshortening(const MatX& h, const double* e, const double* rate, const double* accel) {
  double u = 0.0, u_rate = 0.0, u_accel = 0.0;
  for (Eigen::Index i = 0; i < h.rows(); ++i) {
    double he = 0.0, hr = 0.0, ha = 0.0;
    for (Eigen::Index j = 0; j < h.cols(); ++j) he += h(i, j) * e[j], hr += h(i, j) * rate[j], ha += h(i, j) * accel[j];
    u -= 0.5 * e[i] * he;
    u_rate -= rate[i] * he;
    u_accel -= accel[i] * he + rate[i] * hr;
  }
  return Vec3(u, u_rate, u_accel);
}

PointMotion point_motion(const Body& b, const StationModes& m, const VecX& q, const VecX& v, const VecX& v_dot) {
  const int ny = b.beam.modes_y;
  const double* e = q.data() + b.idx_modes_q;
  const double* r = v.data() + b.idx_modes_v;
  const double* a = v_dot.data() + b.idx_modes_v;
  const Vec3 wy = modal_sums(m.wy, e, r, a), wz = modal_sums(m.wz, e + ny, r + ny, a + ny);
  Vec3 u(m.station, 0.0, 0.0);
  if (b.beam.geometric_stiffening) u += foreshortening(m.hy, e, r, a) + foreshortening(m.hz, e + ny, r + ny, a + ny);
  return {Vec3(u[0], wy[0], wz[0]), Vec3(u[1], wy[1], wz[1]), Vec3(u[2], wy[2], wz[2])};
}

}  // namespace

std::vector<SectionLoad> beam_section_loads(const Model& model, const Data& data, const VecX& q, const VecX& v,
                                            const VecX& v_dot, const std::vector<SectionLoad>& roots,
                                            const SectionStations& stations) {
  const int body = stations.body;
  const Body& b = model.bodies[body];
  const FrameState& root = data.body[body];
  const Mat3& rot = root.rotation;
  // In the root frame: a point at s moving at s_dot (relative to the root) has
  // a + 2 W x v - g = A + B s + C s_dot + s_ddot, with the root's acceleration a0
  // and angular alpha, velocity v0 and angular velocity w, the orbital rate W and
  // the tidal field g0 + G s about the root, to first order as the dynamics sums a
  // beam's points: A = a0 + 2 W x v0 - g0, B = [alpha]x + [w]x [w]x + 2 [W]x [w]x - G,
  // C = 2 [w + W]x (body_dynamics.cpp, beam_inertial_bias).
  const Vec6 acc = root.jacobian * v_dot + root.bias;
  const Vec3 big_omega(0.0, model.orbit.rate, 0.0);
  const Vec3 w = rot.transpose() * root.omega, big_w = rot.transpose() * big_omega;
  const Vec3 alpha = rot.transpose() * acc.tail<3>();
  Vec3 a = rot.transpose() * (acc.head<3>() + 2.0 * big_omega.cross(root.velocity));
  Mat3 bm = detail::skew(alpha) + (detail::skew(w) + 2.0 * detail::skew(big_w)) * detail::skew(w);
  if (model.orbit.rate != 0.0) {
    const detail::TidalField g = detail::tidal_field(model.orbit, root.position);
    a -= rot.transpose() * g.acceleration;
    bm -= rot.transpose() * g.gradient * rot;
  }
  const Mat3 cm = 2.0 * detail::skew(w + big_w);
  const Vec3 ex = Vec3::UnitX(), w_inertial = w + big_w;
  const int nt = b.beam.modes_torsion, it = b.idx_modes_v + b.beam.modes_y + b.beam.modes_z;
  const bool twisting = detail::slices_twist(b.beam);
  const double polar_per_mass = b.beam.polar_inertia * b.beam.length / b.beam.mass;
  // The load carried past the stretches so far, root axes: force, and moment about the root origin.
  Vec3 force = roots[body].force, moment = roots[body].moment;
  double from = 0.0;
  std::vector<SectionLoad> out;
  for (size_t j = 0; j < stations.station.size(); ++j) {
    const double s = stations.station[j];
    // Less the stretch before this station: a point's D'Alembert force -m (a + 2 W x v - g).
    double polar = 0.0, twist_rate = 0.0, twist_accel = 0.0;  // its slices' polar inertia and sums j theta
    for (size_t k = 0; k < stations.points[j].size(); ++k) {
      const StationModes& modes = stations.points[j][k];
      const PointMotion p = point_motion(b, modes, q, v, v_dot);
      const double mass = stations.mass[j][k];
      const Vec3 f = -mass * (a + bm * p.place + cm * p.rate + p.accel);
      force += f;
      moment += p.place.cross(f);
      const double jk = polar_per_mass * mass;
      polar += jk;
      for (int i = 0; twisting && i < nt; ++i)
        twist_rate += jk * modes.twist[i] * v[it + i], twist_accel += jk * modes.twist[i] * v_dot[it + i];
    }
    if (polar > 0.0) {
      // The slices' rotary inertia about the beam axis, I = j e_x e_x^T each, turning
      // with the root and their twist (local_bias's terms, summed over the stretch):
      // -sum I (alpha_k + W x w_k) - W_k x I W_k, with w_k = w + e_x theta_dot_k.
      moment -= (polar * ex.dot(alpha + big_w.cross(w)) + twist_accel) * ex +
                w_inertial.cross(ex) * (polar * w_inertial.dot(ex) + twist_rate);
      if (model.orbit.rate != 0.0) {  // their gravity gradient, at the stretch's middle
        const Vec3 middle = Vec3(0.5 * (from + s), 0.0, 0.0);
        const detail::GravityGradient gg = detail::gravity_gradient(
            model.orbit, root.position + rot * middle, polar * rot.col(0) * rot.col(0).transpose());
        force += rot.transpose() * gg.force;
        moment += middle.cross(rot.transpose() * gg.force) + rot.transpose() * gg.torque;
      }
    }
    // Less the bodies mounted on that stretch (what the beam exerts on them).
    for (size_t c = static_cast<size_t>(body) + 1; c < model.bodies.size(); ++c) {
      const Body& child = model.bodies[c];
      if (child.parent != body || model.welded[c] || !(child.mount.station >= from && child.mount.station < s)) continue;
      const Mat3 to_root = rot.transpose() * data.body[c].rotation;
      const Vec3 fc = to_root * roots[c].force;
      force -= fc;
      moment -= to_root * roots[c].moment + (rot.transpose() * (data.body[c].position - root.position)).cross(fc);
    }
    // From the root origin to the section's centre.
    const Vec3 centre = point_motion(b, stations.at[j], q, v, v_dot).place;
    out.push_back({force, moment - centre.cross(force)});
    from = s;
  }
  return out;
}

}  // namespace postcapture
