#include "algorithm/body_dynamics.hpp"

#include <stdexcept>
#include <string>

#include "algorithm/foreshortening.hpp"
#include "algorithm/gravity.hpp"
#include "spatial/small_sums.hpp"

namespace postcapture::detail {

namespace {

void local_mass(const Element& e, LocalMatrix& m) {
  if (e.rigidly_attached) {
    // L^T diag(m, I) L for L = [I, -[r]x; 0, I]: the spatial inertia about the root origin.
    m.block<3, 3>(3, 3) += e.inertia;
    if (e.mass == 0.0) return;  // a beam's rotary inertia, carried by a massless element
    const Mat3 mr = e.mass * skew(e.arm);
    m.block<3, 3>(0, 0).diagonal().array() += e.mass;
    m.block<3, 3>(0, 3) -= mr;
    m.block<3, 3>(3, 0) += mr;
    m.block<3, 3>(3, 3) += point_inertia(e.mass, e.arm);
    return;
  }
  const auto lv = e.local.topRows<3>();
  m.noalias() += e.mass * lv.transpose() * lv;
  if (e.rotates) {
    const auto lw = e.local.bottomRows<3>();
    m.noalias() += lw.transpose() * (e.inertia * lw);
  }
}

// Mass moments of a deformed beam's Gauss points, with s = (x + u, w_y, w_z) a
// point's place in the body frame (u the foreshortening, zero for a linear beam),
// from the beam integrals at the current modal amplitudes: sum m s, sum m s s^T,
// and the rows of sum m phi s^T per mode. A foreshortened point's velocity has
// the extra part -e_x g^T eta_dot; its sums (the beam integrals of a linear beam
// have no analogue for them) are the foreshortening moments.
struct BeamMoments {
  Vec3 first;
  Mat3 second;
  ModeVector myy_ey, mzz_ez, myz_ez, mzy_ey;  // sum m phi_y w_y, m phi_z w_z, m phi_y w_z, m phi_z w_y
  // With geometric stiffening only; the rates only if beam_moments was given v.
  ForeshorteningMoments fs;
  ForeshorteningRateMoments fr;
};

// m x (m^T x if Transpose) for the beam integrals' few rows and columns: plain
// loops, as small_sums.hpp's dots (Eigen's products of runtime size cost more than
// their terms here).
template <bool Transpose, class X>
ModeVector times(const MatX& m, const X& x) {
  const Eigen::Index rows = Transpose ? m.cols() : m.rows(), cols = Transpose ? m.rows() : m.cols();
  ModeVector y(rows);
  for (Eigen::Index i = 0; i < rows; ++i) {
    double sum = 0.0;
    for (Eigen::Index j = 0; j < cols; ++j) sum += (Transpose ? m(j, i) : m(i, j)) * x[j];
    y[i] = sum;
  }
  return y;
}

// The bending entries (y modes, then z modes) of the body's modal block of x at offset.
BendingVector bending_amplitudes(const Body& b, const VecX& x, int offset) {
  return x.segment(offset, b.beam.modes_y + b.beam.modes_z);
}

BeamMoments beam_moments(const Body& b, const BeamDiscretization& d, const VecX& q, const VecX* v) {
  const BeamIntegrals& in = d.integrals;
  const int ny = b.beam.modes_y, nz = b.beam.modes_z;
  const auto ey = q.segment(b.idx_modes_q, ny), ez = q.segment(b.idx_modes_q + ny, nz);
  BeamMoments s;
  s.myy_ey = times<false>(in.myy, ey);
  s.mzz_ez = times<false>(in.mzz, ez);
  s.myz_ez = times<false>(in.myz, ez);
  s.mzy_ey = times<true>(in.myz, ey);
  s.first = Vec3(in.sx, dot(in.ay, ey), dot(in.az, ez));
  const double sxy = dot(in.by, ey), sxz = dot(in.bz, ez);
  const double syy = dot(ey, s.myy_ey), szz = dot(ez, s.mzz_ez), syz = dot(ey, s.myz_ez);
  s.second << in.sxx, sxy, sxz, sxy, syy, syz, sxz, syz, szz;
  if (!b.beam.geometric_stiffening) return s;
  const BendingVector e = bending_amplitudes(b, q, b.idx_modes_q);
  if (v) {
    const BendingVector e_dot = bending_amplitudes(b, *v, b.idx_modes_v);
    foreshortening_moments(d.foreshortening, ny, e, &e_dot, s.fs, &s.fr);
  } else {
    foreshortening_moments(d.foreshortening, ny, e, nullptr, s.fs, nullptr);
  }
  const Vec3 us(s.fs.ux, s.fs.uw[0], s.fs.uw[1]);
  s.first.x() += s.fs.u;
  s.second.row(0) += us.transpose();
  s.second.col(0) += us;
  s.second(0, 0) += s.fs.uu;
  return s;
}

// Sum of m L^T L over a beam's Gauss points (point masses and twisting slices),
// from the beam moments: u = (root velocity, root angular velocity, modal rates).
void beam_local_mass(const Body& b, const BeamIntegrals& in, const BeamMoments& s, bool foreshortened,
                     const FrameState& root, LocalMatrix& m) {
  const int ny = b.beam.modes_y, nz = b.beam.modes_z, nt = b.beam.modes_torsion;
  const Mat3& rot = root.rotation;
  const Vec3 ax = rot.col(0);
  m.block<3, 3>(0, 0) += in.mass * Mat3::Identity();
  const Mat3 vw = -skew(rot * s.first);
  m.block<3, 3>(0, 3) += vw;
  m.block<3, 3>(3, 0) += vw.transpose();
  m.block<3, 3>(3, 3) += rot * (s.second.trace() * Mat3::Identity() - s.second) * rot.transpose();
  // Twisting slices (with torsion modes); without, their inertia is a rigid element.
  if (nt > 0) m.block<3, 3>(3, 3) += in.polar * ax * ax.transpose();
  // A bending mode's columns: sum m S_j and sum m s x S_j, S_j = d(s_dot)/d(eta_dot_j).
  auto mode_column = [&](int j, Vec3 lin, Vec3 ang) {  // j: bending mode, y modes then z modes
    if (foreshortened) {
      const auto gm = s.fs.g.row(j);
      lin.x() -= gm[0];
      ang += Vec3(0.0, -gm[3], gm[2]);
    }
    m.block<3, 1>(0, 6 + j) += rot * lin;
    m.block<3, 1>(3, 6 + j) += rot * ang;
  };
  for (int j = 0; j < ny; ++j)
    mode_column(j, Vec3(0.0, in.ay[j], 0.0),
                Vec3(-s.myz_ez[j], 0.0, in.by[j] + (foreshortened ? s.fs.phi_u[j] : 0.0)));
  for (int j = 0; j < nz; ++j)
    mode_column(ny + j, Vec3(0.0, 0.0, in.az[j]),
                Vec3(s.mzy_ey[j], -in.bz[j] - (foreshortened ? s.fs.phi_u[ny + j] : 0.0), 0.0));
  for (int j = 0; j < nt; ++j) m.block<3, 1>(3, 6 + ny + nz + j) += ax * in.ct[j];
  m.bottomLeftCorner(ny + nz + nt, 6) = m.topRightCorner(6, ny + nz + nt).transpose();
  m.block(6, 6, ny, ny) += in.myy;
  m.block(6 + ny, 6 + ny, nz, nz) += in.mzz;
  m.block(6 + ny + nz, 6 + ny + nz, nt, nt) += in.ctt;
  if (foreshortened) m.block(6, 6, ny + nz, ny + nz) += s.fs.gg;
}

// The inertia and gravity forces of a beam's point masses, -sum m L^T (a + 2 W x v
// - g), from the beam moments. In the body frame a point at s moving at s_dot has
// a + 2 W x v - g = A + B s + C s_dot + s_ddot_bias, with the root's bias
// acceleration a0 and angular (a_w), velocity v0 and angular velocity w, the
// orbital rate W, and the tidal field g0 + G s about the root (tidal_field):
// A = a0 + 2 W x v0 - g0, B = [a_w]x + [w]x [w]x + 2 [W]x [w]x - G, C = 2 [w + W]x;
// the relative bias s_ddot_bias = (u_bias, 0, 0) is the foreshortening's.
void beam_inertial_bias(const Body& b, const BeamDiscretization& d, const BeamMoments& s,
                        const FrameState& root, const Orbit& orbit, const VecX& v, LocalVector& c) {
  const BeamIntegrals& in = d.integrals;
  const int ny = b.beam.modes_y, nz = b.beam.modes_z;
  const auto edy = v.segment(b.idx_modes_v, ny), edz = v.segment(b.idx_modes_v + ny, nz);
  const Mat3& rot = root.rotation;
  const Vec3 big_omega(0.0, orbit.rate, 0.0);
  const Vec3 w = rot.transpose() * root.omega, big_w = rot.transpose() * big_omega;
  Vec3 a = rot.transpose() * (root.bias.head<3>() + 2.0 * big_omega.cross(root.velocity));
  const Mat3 wx = skew(w);
  Mat3 bm = skew(rot.transpose() * root.bias.tail<3>()) + (wx + 2.0 * skew(big_w)) * wx;
  if (orbit.rate != 0.0) {  // free space has no field (a long chain notices the products)
    const TidalField g = tidal_field(orbit, root.position);
    a -= rot.transpose() * g.acceleration;
    bm -= rot.transpose() * g.gradient * rot;
  }
  const Mat3 cm = 2.0 * skew(w + big_w);
  // Rate moments: sum m s_dot, sum m s_dot s^T and, per mode, sum m phi s_dot.
  const ModeVector myy_edy = times<false>(in.myy, edy), mzz_edz = times<false>(in.mzz, edz);
  const ModeVector myz_edz = times<false>(in.myz, edz), mzy_edy = times<true>(in.myz, edy);
  Vec3 first_rate(0.0, dot(in.ay, edy), dot(in.az, edz));
  Mat3 rate_second;
  rate_second << 0.0, 0.0, 0.0, dot(in.by, edy), dot(edy, s.myy_ey), dot(edy, s.myz_ez), dot(in.bz, edz),
      dot(edz, s.mzy_ey), dot(edz, s.mzz_ez);
  // The foreshortening's share: u_dot in s_dot, u in s, the relative bias.
  const bool f = b.beam.geometric_stiffening;
  Vec3 relative_force = Vec3::Zero(), relative_moment = Vec3::Zero();
  const ForeshorteningRateMoments& fr = s.fr;
  if (f) {
    first_rate.x() = fr.ud;
    rate_second.row(0) = Vec3(fr.ud_xu, fr.ud_w[0], fr.ud_w[1]).transpose();
    rate_second(1, 0) += fr.u_wd[0];
    rate_second(2, 0) += fr.u_wd[1];
    relative_force.x() = fr.ub;
    relative_moment = Vec3(0.0, fr.ub_w[1], -fr.ub_w[0]);
  }
  // Sum over the points of m (A + B s + C s_dot + s_ddot_bias), of s x m (...) (the
  // vector of the skew part of sum m (...) s^T), and of each mode's share.
  const Vec3 force = in.mass * a + bm * s.first + cm * first_rate + relative_force;
  const Mat3 n = bm * s.second + cm * rate_second;
  const Vec3 moment =
      s.first.cross(a) + Vec3(n(2, 1) - n(1, 2), n(0, 2) - n(2, 0), n(1, 0) - n(0, 1)) + relative_moment;
  c.head<3>() -= rot * force;
  c.segment<3>(3) -= rot * moment;
  for (int j = 0; j < ny; ++j)
    c[6 + j] -= in.ay[j] * a.y() + bm.row(1).dot(Vec3(in.by[j] + (f ? s.fs.phi_u[j] : 0.0), s.myy_ey[j], s.myz_ez[j])) +
                cm.row(1).dot(Vec3(f ? fr.phi_ud[j] : 0.0, myy_edy[j], myz_edz[j]));
  for (int j = 0; j < nz; ++j)
    c[6 + ny + j] -= in.az[j] * a.z() +
                     bm.row(2).dot(Vec3(in.bz[j] + (f ? s.fs.phi_u[ny + j] : 0.0), s.mzy_ey[j], s.mzz_ez[j])) +
                     cm.row(2).dot(Vec3(f ? fr.phi_ud[ny + j] : 0.0, mzy_edy[j], mzz_edz[j]));
  if (!f) return;
  // Mode j's share of the axial motion: -sum m g_j (A + B s + C s_dot + bias)_x.
  for (int j = 0; j < ny + nz; ++j)
    c[6 + j] += s.fs.g(j, 0) * a.x() + bm.row(0).dot(s.fs.g.row(j).tail<3>()) +
                cm.row(0).dot(fr.g.row(j).head<3>()) + fr.g(j, 3);
}

// Kane's method: generalized active minus inertia forces of one element, with the
// inertial acceleration a_rel + 2 W x v_rel (the centrifugal and gravity parts are
// the tidal field) and the angular acceleration alpha_rel + W x omega_rel.

void local_bias(const Model& model, const FrameState& root, const Element& e, LocalVector& c, PointLoads& loads) {
  const Vec3 big_omega(0.0, model.orbit.rate, 0.0);
  // A Gauss point's translational inertia and gravity are in beam_inertial_bias.
  Vec3 force = Vec3::Zero();
  if (e.beam_point < 0 && e.mass != 0.0)
    force = e.mass * (tidal_acceleration(model.orbit, e.position) - e.bias.head<3>() -
                      2.0 * big_omega.cross(e.velocity));
  Vec3 moment = Vec3::Zero();
  if (e.rotates) {
    const Vec3 w_inertial = big_omega + e.omega;
    const GravityGradient gg = gravity_gradient(model.orbit, e.position, e.inertia);
    force += gg.force;
    moment = gg.torque - e.inertia * (e.bias.tail<3>() + big_omega.cross(e.omega)) -
             w_inertial.cross(e.inertia * w_inertial);
  }
  if (e.beam_point < 0 && !e.rigidly_attached) {
    c += e.local.topRows<3>().transpose().lazyProduct(force) + e.local.bottomRows<3>().transpose().lazyProduct(moment);
    return;
  }
  // L^T (force, moment) of a rigidly attached element or a Gauss point; a Gauss
  // point's modal part is summed once per beam (add_beam_loads).
  c.head<3>() += force;
  c.segment<3>(3) += (e.position - root.position).cross(force) + moment;
  if (e.beam_point < 0) return;
  const int k = e.beam_point;
  const Mat3& rot = root.rotation;
  loads.x[k] = rot.col(0).dot(force);
  loads.y[k] = rot.col(1).dot(force);
  loads.z[k] = rot.col(2).dot(force);
  loads.twist[k] = rot.col(0).dot(moment);
}

// Modal forces S_k^T F_k of the point loads; a foreshortened point's axial load
// works through -g_k^T.
void add_beam_loads(const Body& b, const BeamDiscretization& d, const BeamPoints& p,
                    const PointLoads& loads, LocalVector& c) {
  const int ny = b.beam.modes_y, nz = b.beam.modes_z, nt = b.beam.modes_torsion;
  c.segment(6, ny) += d.shape_y.transpose().lazyProduct(loads.y);
  c.segment(6 + ny, nz) += d.shape_z.transpose().lazyProduct(loads.z);
  c.segment(6 + ny + nz, nt) += d.shape_t.transpose().lazyProduct(loads.twist);
  if (p.foreshortened) c.segment(6, ny + nz) -= p.g.transpose().lazyProduct(loads.x);
}

}  // namespace

void body_dynamics(const Model& model, const Data& data, int i, const VecX& q, const VecX& v, LocalMatrix* m,
                   LocalVector* c, BodyScratch& scratch) {
  const Body& b = model.bodies[i];
  const int n = 6 + b.n_modes;
  if (m) m->setZero(n, n);
  if (c) c->setZero(n);
  if (model.welded[i]) return;  // in an ancestor's composite
  const BeamDiscretization& d = model.beams[i];
  BeamPoints& points = scratch.points;
  PointLoads& loads = scratch.loads;
  // Beyond the beam moments' loads, a Gauss point carries only its twisting slice's.
  const bool twisting = b.flexible && slices_twist(b.beam);
  if (b.flexible) {
    const BeamMoments moments = beam_moments(b, d, q, c ? &v : nullptr);
    const bool f = b.beam.geometric_stiffening;
    if (m) beam_local_mass(b, d.integrals, moments, f, data.body[i], *m);
    if (c) beam_inertial_bias(b, d, moments, data.body[i], model.orbit, v, *c);
  }
  if (twisting) {
    beam_points(b, d, q, v, false, points);
    loads.x.setZero(d.station.size());
    loads.y.setZero(d.station.size());
    loads.z.setZero(d.station.size());
    loads.twist.setZero(d.station.size());
  }
  auto visit = [&](const Element& e) {
    if (m && e.beam_point < 0) local_mass(e, *m);
    if (c) local_bias(model, data.body[i], e, *c, loads);
  };
  if (twisting) body_elements<PointMotion::Placement>(model, data, i, q, v, points, visit);
  else body_elements<PointMotion::Skipped>(model, data, i, q, v, points, visit);
  if (!c || !b.flexible) return;
  if (twisting) add_beam_loads(b, d, points, loads, *c);
  // The elastic and damping forces, column by column (a handful of modes).
  const int iq = b.idx_modes_q, iv = b.idx_modes_v, nm = b.n_modes;
  for (int j = 0; j < nm; ++j) {
    const double eta = q[iq + j], eta_dot = v[iv + j];
    for (int k = 0; k < nm; ++k) (*c)[6 + k] -= d.stiffness(k, j) * eta + d.damping(k, j) * eta_dot;
  }
}

void require_finalized(const Model& model) {
  if (!model.finalized) throw std::logic_error("model not finalized: call finalize(model) first");
}

void check_force(const Model& model, const VecX& f) {
  if (f.size() != model.nv && f.size() != 0)
    throw std::invalid_argument("f has size " + std::to_string(f.size()) + ", expected nv = " + std::to_string(model.nv));
}

}  // namespace postcapture::detail
