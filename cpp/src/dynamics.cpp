#include "postcapture/dynamics.hpp"

#include <cmath>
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
  if (e.rigidly_attached) {
    // L^T diag(m, I) L for L = [I, -[r]x; 0, I]: the spatial inertia about the root origin.
    const Mat3 mr = e.mass * detail::skew(e.arm);
    m.block<3, 3>(0, 0).diagonal().array() += e.mass;
    m.block<3, 3>(0, 3) -= mr;
    m.block<3, 3>(3, 0) += mr;
    m.block<3, 3>(3, 3) += e.inertia + e.mass * (e.arm.squaredNorm() * Mat3::Identity() - e.arm * e.arm.transpose());
    return;
  }
  const auto lv = e.local.topRows<3>();
  m.noalias() += e.mass * lv.transpose() * lv;
  if (e.rotates) {
    const auto lw = e.local.bottomRows<3>();
    m.noalias() += lw.transpose() * (e.inertia * lw);
  }
}

// Sum of m L^T L over a beam's Gauss points (point masses and twisting slices),
// from the beam integrals: u = (root velocity, root angular velocity, modal rates).
void beam_local_mass(const Body& b, const BeamDiscretization& d, const FrameState& root, const VecX& q,
                     LocalMatrix& m) {
  const BeamIntegrals& in = d.integrals;
  const int ny = b.beam.modes_y, nz = b.beam.modes_z, nt = b.beam.modes_torsion;
  const auto ey = q.segment(b.idx_modes_q, ny), ez = q.segment(b.idx_modes_q + ny, nz);
  const Mat3& rot = root.rotation;
  // First and second moments of the deformed beam in its body frame.
  const Vec3 p1(in.sx, in.ay.dot(ey), in.az.dot(ez));
  const double sxy = in.by.dot(ey), sxz = in.bz.dot(ez);
  // Fixed-capacity temporaries (at most 12 modes per direction): no heap allocation.
  using ModeVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 12, 1>;
  const ModeVector myy_ey = in.myy * ey, mzz_ez = in.mzz * ez, myz_ez = in.myz * ez;
  const ModeVector mzy_ey = in.myz.transpose() * ey;
  const double syy = ey.dot(myy_ey), szz = ez.dot(mzz_ez), syz = ey.dot(myz_ez);
  Mat3 p2;
  p2 << in.sxx, sxy, sxz, sxy, syy, syz, sxz, syz, szz;
  const Vec3 ax = rot.col(0);
  m.block<3, 3>(0, 0) += in.mass * Mat3::Identity();
  const Mat3 vw = -detail::skew(rot * p1);
  m.block<3, 3>(0, 3) += vw;
  m.block<3, 3>(3, 0) += vw.transpose();
  m.block<3, 3>(3, 3) += rot * (p2.trace() * Mat3::Identity() - p2) * rot.transpose();
  // Twisting slices (with torsion modes); without, their inertia is a rigid element.
  if (nt > 0) m.block<3, 3>(3, 3) += in.polar * ax * ax.transpose();
  for (int j = 0; j < ny; ++j) {
    const Vec3 lin = rot.col(1) * in.ay[j], ang = rot * Vec3(-myz_ez[j], 0.0, in.by[j]);
    m.block<3, 1>(0, 6 + j) += lin;
    m.block<3, 1>(3, 6 + j) += ang;
  }
  for (int j = 0; j < nz; ++j) {
    const Vec3 lin = rot.col(2) * in.az[j], ang = rot * Vec3(mzy_ey[j], -in.bz[j], 0.0);
    m.block<3, 1>(0, 6 + ny + j) += lin;
    m.block<3, 1>(3, 6 + ny + j) += ang;
  }
  for (int j = 0; j < nt; ++j) m.block<3, 1>(3, 6 + ny + nz + j) += ax * in.ct[j];
  m.bottomLeftCorner(ny + nz + nt, 6) = m.topRightCorner(6, ny + nz + nt).transpose();
  m.block(6, 6, ny, ny) += in.myy;
  m.block(6 + ny, 6 + ny, nz, nz) += in.mzz;
  m.block(6 + ny + nz, 6 + ny + nz, nt, nt) += in.ctt;
}

// Kane's method: generalized active minus inertia forces of one element, with the
// inertial acceleration a_rel + 2 W x v_rel (the centrifugal and gravity parts are
// the tidal field) and the angular acceleration alpha_rel + W x omega_rel.
// A beam's Gauss-point forces along the deflection directions and moments about
// its axis; the modal forces are their products with the shape functions.
struct PointLoads {
  detail::PointValues y, z, twist;
};

void local_bias(const Model& model, const FrameState& root, const Element& e, LocalVector& c, PointLoads& loads) {
  const Vec3 big_omega(0.0, model.orbit.rate, 0.0);
  Vec3 force = e.mass * (detail::tidal_acceleration(model.orbit, e.position) - e.bias.head<3>() -
                         2.0 * big_omega.cross(e.velocity));
  Vec3 moment = Vec3::Zero();
  if (e.rotates) {
    const Vec3 w_inertial = big_omega + e.omega;
    const detail::GravityGradient gg = detail::gravity_gradient(model.orbit, e.position, e.inertia);
    force += gg.force;
    moment = gg.torque - e.inertia * (e.bias.tail<3>() + big_omega.cross(e.omega)) -
             w_inertial.cross(e.inertia * w_inertial);
  }
  if (e.beam_point < 0) {
    c.noalias() += e.local.topRows<3>().transpose() * force + e.local.bottomRows<3>().transpose() * moment;
    return;
  }
  // A Gauss point: J^T (force, moment); the modal part once per beam (beam_loads).
  const int k = e.beam_point;
  const Mat3& rot = root.rotation;
  c.head<3>() += force;
  c.segment<3>(3) += (e.position - root.position).cross(force) + moment;
  loads.y[k] = rot.col(1).dot(force);
  loads.z[k] = rot.col(2).dot(force);
  loads.twist[k] = rot.col(0).dot(moment);
}

void add_beam_loads(const Body& b, const BeamDiscretization& d, const PointLoads& loads, LocalVector& c) {
  const int ny = b.beam.modes_y, nz = b.beam.modes_z, nt = b.beam.modes_torsion;
  c.segment(6, ny) += d.shape_y.transpose().lazyProduct(loads.y);
  c.segment(6 + ny, nz) += d.shape_z.transpose().lazyProduct(loads.z);
  c.segment(6 + ny + nz, nt) += d.shape_t.transpose().lazyProduct(loads.twist);
}

// Maps a body's local sums to v: u = G v with G = [root Jacobian; mode selection].
// Only the columns in the body's support can be nonzero, and only the lower
// triangle of M is formed (evaluate() mirrors it). `work` is a 6 x nv scratch.
void assemble(const Model& model, int i, const FrameState& root, const LocalMatrix& ml, const LocalVector& cl,
              Mat6X& work, MatX* m, VecX* c) {
  const Body& b = model.bodies[i];
  const std::vector<int>& s = model.support[i];
  const int nm = b.n_modes, iv = b.idx_modes_v;
  const auto& j = root.jacobian;
  if (m) {
    // A free base's translation columns are (e_k, 0) for every body.
    const bool free_base = model.bodies[0].joint == JointType::Free;
    for (int col : s)
      if (free_base && col < 3) work.col(col) = ml.topLeftCorner<6, 6>().col(col);
      else work.col(col).noalias() = ml.topLeftCorner<6, 6>() * j.col(col);
    for (size_t x = 0; x < s.size(); ++x)
      for (size_t y = 0; y <= x; ++y) (*m)(s[x], s[y]) += j.col(s[x]).dot(work.col(s[y]));
    // The body's own modes come after every index of its support.
    for (int k = 0; k < nm; ++k) {
      for (int col : s) (*m)(iv + k, col) += ml.row(6 + k).head<6>().dot(j.col(col));
      for (int l = 0; l <= k; ++l) (*m)(iv + k, iv + l) += ml(6 + k, 6 + l);
    }
  }
  if (c) {
    for (int col : s) (*c)[col] += j.col(col).dot(cl.head<6>());
    if (nm > 0) c->segment(iv, nm) += cl.tail(nm);
  }
}

void add_elastic_forces(const Model& model, const VecX& q, const VecX& v, VecX& c) {
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& b = model.bodies[i];
    if (!b.flexible) continue;
    const BeamDiscretization& d = model.beams[i];
    c.segment(b.idx_modes_v, b.n_modes).noalias() -= d.stiffness * q.segment(b.idx_modes_q, b.n_modes);
    c.segment(b.idx_modes_v, b.n_modes).noalias() -= d.damping * v.segment(b.idx_modes_v, b.n_modes);
  }
}

// x = A^-1 b for a symmetric positive definite A by Cholesky (l: the factor). Plain
// loops: at the sizes of these models (n ~ 10-40) Eigen's blocked LLT and
// triangular solvers spend more in dispatch than in arithmetic.
void solve_spd(const MatX& a, MatX& l, const VecX& b, VecX& x) {
  const Eigen::Index n = a.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    double d = a(j, j);
    for (Eigen::Index k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
    if (!(d > 0.0)) throw std::runtime_error("forward_dynamics: mass matrix is not positive definite");
    const double ljj = std::sqrt(d);
    l(j, j) = ljj;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      double s = a(i, j);
      for (Eigen::Index k = 0; k < j; ++k) s -= l(i, k) * l(j, k);
      l(i, j) = s / ljj;
    }
  }
  x = b;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index k = 0; k < i; ++k) x[i] -= l(i, k) * x[k];
    x[i] /= l(i, i);
  }
  for (Eigen::Index i = n; i-- > 0;) {
    for (Eigen::Index k = i + 1; k < n; ++k) x[i] -= l(k, i) * x[k];
    x[i] /= l(i, i);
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
  PointLoads loads;
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& b = model.bodies[i];
    if (model.welded[i]) continue;  // in an ancestor's composite
    const int n = 6 + b.n_modes;
    ml.setZero(n, n);
    cl.setZero(n);
    const BeamDiscretization& d = model.beams[i];
    if (m && b.flexible) beam_local_mass(b, d, data.body[i], q, ml);
    if (b.flexible) {
      loads.y.setZero(d.station.size());
      loads.z.setZero(d.station.size());
      loads.twist.setZero(d.station.size());
    }
    detail::body_elements(model, data, static_cast<int>(i), q, v, [&](const Element& e) {
      if (m && e.beam_point < 0) local_mass(e, ml);
      if (c) local_bias(model, data.body[i], e, cl, loads);
    });
    if (c && b.flexible) add_beam_loads(b, d, loads, cl);
    assemble(model, static_cast<int>(i), data.body[i], ml, cl, data.scratch.jacobian, m, c);
  }
  if (m)
    for (Eigen::Index col = 1; col < m->cols(); ++col)
      for (Eigen::Index row = 0; row < col; ++row) (*m)(row, col) = (*m)(col, row);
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
  solve_spd(data.mass_matrix, data.cholesky, data.generalized_force, data.acceleration);
  return data.acceleration;
}

}  // namespace postcapture
