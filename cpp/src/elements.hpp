// The mass elements of a model: each rigid body at its centre of mass, each Gauss
// point of a beam (a point mass carrying the polar inertia of its slice, which
// twists with the beam), and each beam's tip mass. M, c, energies and momenta
// are sums over them, so they are consistent with one another by construction.
#pragma once

#include "postcapture/data.hpp"
#include "postcapture/model.hpp"
#include "spatial.hpp"
#include "station.hpp"

namespace postcapture::detail {

struct Element {
  double mass;
  Mat3 inertia;          // about the element's centre of mass, orbital axes
  bool rotates;          // false: a point mass (inertia is zero)
  const FrameState* frame;
};

// Calls visit(const Element&) for every element; forward_kinematics must have run.
template <class Visit>
void for_each_element(const Model& model, Data& data, const VecX& q, const VecX& v, Visit&& visit) {
  FrameState& e = data.scratch;
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& b = model.bodies[i];
    const FrameState& root = data.body[i];
    if (!b.flexible) {
      compose_offset(root, b.rigid.com, Mat3::Identity(), e);
      visit(Element{b.rigid.mass, root.rotation * b.rigid.inertia * root.rotation.transpose(), true, &e});
      continue;
    }
    const BeamDiscretization& d = model.beams[i];
    const BeamProperties& beam = b.beam;
    const int ny = beam.modes_y, nz = beam.modes_z, nt = beam.modes_torsion;
    const auto eta = q.segment(b.idx_modes_q, b.n_modes);
    const auto rate = v.segment(b.idx_modes_v, b.n_modes);
    const Mat3& r = root.rotation;
    const Vec3 ax = r.col(0), ay = r.col(1), az = r.col(2);
    const double rho = beam.mass / beam.length;
    for (int k = 0; k < d.station.size(); ++k) {
      const double wy = d.shape_y.row(k).dot(eta.head(ny)), wz = d.shape_z.row(k).dot(eta.segment(ny, nz));
      compose_offset(root, Vec3(d.station[k], wy, wz), Mat3::Identity(), e);
      const Vec3 vel_rel = ay * d.shape_y.row(k).dot(rate.head(ny)) + az * d.shape_z.row(k).dot(rate.segment(ny, nz));
      e.velocity += vel_rel;
      e.bias.head<3>() += 2.0 * root.omega.cross(vel_rel);
      e.jacobian.block(0, b.idx_modes_v, 3, ny) += ay * d.shape_y.row(k);
      e.jacobian.block(0, b.idx_modes_v + ny, 3, nz) += az * d.shape_z.row(k);
      if (beam.polar_inertia > 0.0) {
        const double twist_rate = d.shape_t.row(k).dot(rate.tail(nt));
        e.omega += ax * twist_rate;
        e.bias.tail<3>() += root.omega.cross(ax * twist_rate);
        e.jacobian.block(3, b.idx_modes_v + ny + nz, 3, nt) += ax * d.shape_t.row(k);
        const double polar = beam.polar_inertia * d.mass[k] / rho;
        visit(Element{d.mass[k], polar * ax * ax.transpose(), true, &e});
      } else {
        visit(Element{d.mass[k], Mat3::Zero(), false, &e});
      }
    }
    if (beam.tip_mass > 0.0) {
      StationKinematics st;
      station_kinematics(model, static_cast<int>(i), d.tip, q, v, st);
      compose_station(model, static_cast<int>(i), root, st, e);
      visit(Element{beam.tip_mass, e.rotation * beam.tip_inertia * e.rotation.transpose(), true, &e});
    }
  }
}

}  // namespace postcapture::detail
