#include "postcapture/multibody/model.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <tuple>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "postcapture/multibody/beam_modes.hpp"

namespace postcapture {

namespace {

[[noreturn]] void bad(const std::string& where, const std::string& field, double value,
                      const std::string& why) {
  std::ostringstream os;
  os << where << ": " << field << " = " << value << " " << why;
  throw std::invalid_argument(os.str());
}

void require_positive(const std::string& where, const std::string& field, double value) {
  if (!std::isfinite(value) || value <= 0.0) bad(where, field, value, "must be positive and finite");
}

void require_nonnegative(const std::string& where, const std::string& field, double value) {
  if (!std::isfinite(value) || value < 0.0) bad(where, field, value, "must be >= 0 and finite");
}

void require_finite(const std::string& where, const std::string& field, const Eigen::MatrixXd& m) {
  for (int i = 0; i < m.size(); ++i)
    if (!std::isfinite(m.data()[i])) bad(where, field, m.data()[i], "must be finite");
}

// Symmetric and positive definite (semi-definite if allow_zero), with the
// triangle inequality that physical inertia tensors satisfy.
void require_inertia(const std::string& where, const std::string& field, const Mat3& inertia,
                     bool allow_zero) {
  require_finite(where, field, inertia);
  if ((inertia - inertia.transpose()).norm() > 1e-12 * (1.0 + inertia.norm()))
    bad(where, field + " asymmetry", (inertia - inertia.transpose()).norm(), "must be 0 (symmetric)");
  if (allow_zero && inertia.isZero(0.0)) return;
  Eigen::SelfAdjointEigenSolver<Mat3> eig(inertia);
  const Vec3 d = eig.eigenvalues();
  const double tol = 1e-12 * std::max(1.0, d.maxCoeff());
  if (d.minCoeff() <= (allow_zero ? -tol : 0.0))
    bad(where, field + " smallest principal moment", d.minCoeff(), "must be positive (inertia must be positive definite)");
  if (d[0] + d[1] < d[2] - tol)
    bad(where, field + " principal moments", d[2], "violate the triangle inequality I1 + I2 >= I3");
}

void check_frame(const Model& model, const std::string& where, const FrameRef& f) {
  if (f.body < 0 || f.body >= static_cast<int>(model.bodies.size()))
    bad(where, "mount body index", f.body, "does not name an existing body");
  require_finite(where, "mount offset", f.offset);
  require_finite(where, "mount rotation", f.rotation);
  if ((f.rotation.transpose() * f.rotation - Mat3::Identity()).norm() > 1e-9 ||
      f.rotation.determinant() < 0.0)
    bad(where, "mount rotation orthogonality error", (f.rotation.transpose() * f.rotation - Mat3::Identity()).norm(),
        "must be a proper rotation matrix");
  const Body& parent = model.bodies[f.body];
  if (parent.flexible) {
    if (!std::isfinite(f.station) || f.station < 0.0 || f.station > parent.beam.length)
      bad(where, "mount station", f.station, "must lie on the parent beam [0, " + std::to_string(parent.beam.length) + "]");
  }
}

int push_body(Model& model, Body body) {
  for (const Body& b : model.bodies)
    if (b.name == body.name) throw std::invalid_argument("body name '" + body.name + "' is already used");
  if (body.name.empty()) throw std::invalid_argument("body name must not be empty");
  model.bodies.push_back(std::move(body));
  model.finalized = false;
  return static_cast<int>(model.bodies.size()) - 1;
}

Body joint_body(const Model& model, const std::string& name, const FrameRef& mount, JointType joint,
                const Vec3& axis) {
  const std::string where = "body '" + name + "'";
  if (model.bodies.empty()) throw std::invalid_argument(where + ": add the root body first");
  if (joint == JointType::Free)
    throw std::invalid_argument(where + ": only the root may have a free joint");
  check_frame(model, where, mount);
  require_finite(where, "axis", axis);
  Body b;
  b.name = name;
  b.parent = mount.body;
  b.joint = joint;
  b.mount = mount;
  if (joint == JointType::Revolute) {
    // stableNorm: no overflow for huge components (a plain norm of 1e300 is inf).
    if (!(axis.stableNorm() > 0.0)) bad(where, "axis norm", axis.stableNorm(), "must be nonzero");
    b.axis = axis.stableNormalized();
  }
  return b;
}

void check_rigid(const std::string& where, const RigidProperties& r) {
  require_positive(where, "mass", r.mass);
  require_finite(where, "com", r.com);
  require_inertia(where, "inertia", r.inertia, false);
}

void check_beam(const std::string& where, const BeamProperties& b) {
  // Every numeric field is checked, used or not: a NaN anywhere is an input error.
  for (const auto& [field, value] : {std::pair<const char*, double>{"ei_y", b.ei_y}, {"ei_z", b.ei_z}, {"gj", b.gj}})
    require_nonnegative(where, field, value);
  require_positive(where, "length", b.length);
  require_positive(where, "mass", b.mass);
  if (b.modes_y < 0) bad(where, "modes_y", b.modes_y, "must be >= 0");
  if (b.modes_z < 0) bad(where, "modes_z", b.modes_z, "must be >= 0");
  if (b.modes_torsion < 0) bad(where, "modes_torsion", b.modes_torsion, "must be >= 0");
  if (b.modes_y + b.modes_z + b.modes_torsion == 0)
    bad(where, "modes_y + modes_z + modes_torsion", 0, "must be >= 1 for a flexible body (use a rigid body instead)");
  if (b.modes_y > 0) require_positive(where, "ei_y", b.ei_y);
  if (b.modes_z > 0) require_positive(where, "ei_z", b.ei_z);
  if (b.modes_torsion > 0) {
    require_positive(where, "gj", b.gj);
    require_positive(where, "polar_inertia", b.polar_inertia);
  } else {
    require_nonnegative(where, "polar_inertia", b.polar_inertia);
  }
  if (std::max({b.modes_y, b.modes_z, b.modes_torsion}) > BeamProperties::kMaxModes)
    bad(where, "modes per direction", std::max({b.modes_y, b.modes_z, b.modes_torsion}),
        "must be <= " + std::to_string(BeamProperties::kMaxModes));
  require_nonnegative(where, "damping_ratio", b.damping_ratio);
  if (b.bending_shapes != BendingShapes::Cantilever && b.bending_shapes != BendingShapes::TipLoad)
    bad(where, "bending_shapes", static_cast<int>(b.bending_shapes), "must be Cantilever or TipLoad");
  require_nonnegative(where, "tip_mass", b.tip_mass);
  require_inertia(where, "tip_inertia", b.tip_inertia, true);
}

// Integrals of the highest bending and torsion modes that the mass and stiffness
// matrices need: int phi^2, int (L^2 phi'')^2, int x phi, int t^2, int (L t')^2.
Eigen::Matrix<double, 5, 1> highest_mode_integrals(const BeamProperties& b, int n) {
  Eigen::VectorXd x, w;
  gauss_legendre(n, 0.0, b.length, x, w);
  const int kb = std::max({b.modes_y, b.modes_z, 1}), kt = std::max(b.modes_torsion, 1);
  const double l2 = b.length * b.length;
  Eigen::Matrix<double, 5, 1> out = Eigen::Matrix<double, 5, 1>::Zero();
  for (int k = 0; k < n; ++k) {
    const ModeValue m = bending_shape(b.bending_shapes, kb, x[k], b.length), t = torsion_mode(kt, x[k], b.length);
    out += w[k] * Eigen::Matrix<double, 5, 1>(m.w * m.w, l2 * l2 * m.d2w * m.d2w, x[k] * m.w, t.w * t.w,
                                              l2 * t.dw * t.dw);
  }
  return out;
}

// Fewest Gauss points that integrate the products of the highest modes to 1e-12
// relative (the change when four more points are added; below that, rounding in
// the mode shapes takes over): 8 points for one mode, 34 for twelve.
// The search depends on the mode counts and the length only, and is remembered
// for them: a campaign finalizes the same beams once per case, and the search was
// a tenth of reading a scenario.
int gauss_points(const BeamProperties& b) {
  using Key = std::tuple<int, int, int, double, BendingShapes>;
  static std::map<Key, int> known;
  static std::mutex lock;
  const Key key{b.modes_y, b.modes_z, b.modes_torsion, b.length, b.bending_shapes};
  {
    const std::lock_guard<std::mutex> hold(lock);
    if (const auto it = known.find(key); it != known.end()) return it->second;
  }
  constexpr int kMost = 90;  // within detail::kMaxPoints
  int points = kMost;
  for (int n = 6; n < kMost; n += 2) {
    const auto a = highest_mode_integrals(b, n), c = highest_mode_integrals(b, n + 4);
    if (((a - c).array().abs() <= 1e-12 * c.array().abs()).all()) {
      points = n;
      break;
    }
  }
  const std::lock_guard<std::mutex> hold(lock);
  if (known.size() >= 4096) known.clear();  // bounded, for sweeps of the length
  known.emplace(key, points);
  return points;
}

// int_0^s phi_i' phi_j' dx of the first `count` bending modes, by an n-point Gauss
// rule on [0, s] (as accurate as the beam's own rule on [0, L], or more).
MatX slope_products(const BeamProperties& b, int count, double s, int n) {
  MatX h = MatX::Zero(count, count);
  if (count == 0 || s <= 0.0) return h;
  Eigen::VectorXd x, w;
  gauss_legendre(n, 0.0, s, x, w);
  VecX slope(count);
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < count; ++i) slope[i] = bending_shape(b.bending_shapes, i + 1, x[k], b.length).dw;
    h.noalias() += w[k] * slope * slope.transpose();
  }
  return h;
}

// Damping that gives each eigenmode of the clamped beam (of K and M in the span of
// its shape functions) the ratio zeta: C = M X diag(2 zeta omega) X^T M, with X the
// M-orthonormal eigenvectors. For orthogonal shapes (the clamped-free modes) it is
// diag(2 zeta sqrt(K_ii M_ii)); other shapes couple in C as they do in K and M.
MatX modal_damping(const MatX& k, const MatX& m, double zeta) {
  if (k.size() == 0 || zeta == 0.0) return MatX::Zero(k.rows(), k.cols());
  const Eigen::GeneralizedSelfAdjointEigenSolver<MatX> eig(k, m);
  const MatX mx = m * eig.eigenvectors();
  return mx * (2.0 * zeta * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt()).asDiagonal() * mx.transpose();
}

// The sums of ForeshorteningIntegrals over the beam's Gauss points.
void foreshortening_integrals(const BeamProperties& b, BeamDiscretization& d) {
  ForeshorteningIntegrals& f = d.foreshortening;
  const int ny = b.modes_y, nz = b.modes_z, nk = static_cast<int>(d.station.size());
  MatX h(nk, ny * (ny + 1) / 2 + nz * (nz + 1) / 2);
  f.pairs.clear();
  f.pair_of.assign(static_cast<std::size_t>(ny * ny + nz * nz), -1);
  auto plane = [&](int n, int offset, int block, const MatX& products) {
    for (int i = 0; i < n; ++i)
      for (int j = i; j < n; ++j) {
        const int p = static_cast<int>(f.pairs.size());
        h.col(p) = products.col(i * n + j);
        f.pairs.push_back({offset + i, offset + j});
        f.pair_of[static_cast<std::size_t>(block + i * n + j)] = p;
        f.pair_of[static_cast<std::size_t>(block + j * n + i)] = p;
      }
  };
  plane(ny, 0, 0, d.slope_products_y);
  plane(nz, ny, ny * ny, d.slope_products_z);
  MatX phi(nk, ny + nz);
  phi.leftCols(ny) = d.shape_y;
  phi.rightCols(nz) = d.shape_z;
  const MatX mh = d.mass.asDiagonal() * h;
  f.moments.resize(h.cols(), 2 + ny + nz);
  f.moments.col(0) = mh.colwise().sum().transpose();
  f.moments.col(1) = mh.transpose() * d.station;
  f.moments.rightCols(ny + nz) = mh.transpose() * phi;
  const MatX hh = mh.transpose() * h;
  const int np = static_cast<int>(h.cols());
  for (int k = 0; k < 2; ++k) {
    const int n = k ? nz : ny, block = k ? ny * ny : 0;
    f.hh[k].resize(static_cast<Eigen::Index>(np) * n, n);
    for (int l = 0; l < n; ++l)
      for (int i = 0; i < n; ++i)
        f.hh[k].col(l).segment(static_cast<Eigen::Index>(i) * np, np) =
            hh.col(f.pair_of[static_cast<std::size_t>(block + i * n + l)]);
  }
}

void discretize(const Body& body, BeamDiscretization& d) {
  const BeamProperties& b = body.beam;
  const int nk = gauss_points(b);
  Eigen::VectorXd w;
  gauss_legendre(nk, 0.0, b.length, d.station, w);
  const double rho = b.mass / b.length;
  d.mass = rho * w;
  d.shape_y.resize(nk, b.modes_y);
  d.shape_z.resize(nk, b.modes_z);
  d.shape_t.resize(nk, b.modes_torsion);
  const int n = body.n_modes;
  d.stiffness.setZero(n, n);
  d.damping.setZero(n, n);
  d.tip = station_modes(body, b.length);
  d.root_curvature_y.resize(b.modes_y);
  d.root_curvature_z.resize(b.modes_z);
  d.root_twist_rate.resize(b.modes_torsion);
  // Bending block for one plane: K_ij = EI int phi_i'' phi_j'', modal mass for damping.
  auto bending = [&](int count, double ei, int offset, MatX& shape, VecX& curv) {
    MatX d2(nk, count);
    for (int k = 0; k < nk; ++k)
      for (int i = 0; i < count; ++i) {
        const ModeValue m = bending_shape(b.bending_shapes, i + 1, d.station[k], b.length);
        shape(k, i) = m.w;
        d2(k, i) = m.d2w;
      }
    for (int i = 0; i < count; ++i) curv[i] = bending_shape(b.bending_shapes, i + 1, 0.0, b.length).d2w;
    d.stiffness.block(offset, offset, count, count) = ei * d2.transpose() * w.asDiagonal() * d2;
    d.damping.block(offset, offset, count, count) = modal_damping(
        d.stiffness.block(offset, offset, count, count), shape.transpose() * d.mass.asDiagonal() * shape,
        b.damping_ratio);
  };
  bending(b.modes_y, b.ei_y, 0, d.shape_y, d.root_curvature_y);
  bending(b.modes_z, b.ei_z, b.modes_y, d.shape_z, d.root_curvature_z);
  const int ot = b.modes_y + b.modes_z;
  MatX d1(nk, b.modes_torsion);
  for (int k = 0; k < nk; ++k)
    for (int i = 0; i < b.modes_torsion; ++i) {
      const ModeValue m = torsion_mode(i + 1, d.station[k], b.length);
      d.shape_t(k, i) = m.w;
      d1(k, i) = m.dw;
    }
  for (int i = 0; i < b.modes_torsion; ++i) d.root_twist_rate[i] = torsion_mode(i + 1, 0.0, b.length).dw;
  if (b.modes_torsion > 0) {
    d.stiffness.block(ot, ot, b.modes_torsion, b.modes_torsion) = b.gj * d1.transpose() * w.asDiagonal() * d1;
    d.damping.block(ot, ot, b.modes_torsion, b.modes_torsion) =
        modal_damping(d.stiffness.block(ot, ot, b.modes_torsion, b.modes_torsion),
                      b.polar_inertia * d.shape_t.transpose() * w.asDiagonal() * d.shape_t, b.damping_ratio);
  }
  if (b.geometric_stiffening) {
    auto flatten = [&](int count, MatX& out) {
      out.resize(nk, count * count);
      if (count == 0) return;  // no rows to address in an empty matrix
      for (int k = 0; k < nk; ++k)
        out.row(k) = slope_products(b, count, d.station[k], nk).reshaped<Eigen::RowMajor>().transpose();
    };
    flatten(b.modes_y, d.slope_products_y);
    flatten(b.modes_z, d.slope_products_z);
    foreshortening_integrals(b, d);
  }
  BeamIntegrals& in = d.integrals;
  const VecX& m = d.mass;
  const VecX mx = m.cwiseProduct(d.station);
  in.mass = m.sum();
  in.sx = mx.sum();
  in.sxx = mx.dot(d.station);
  in.ay = d.shape_y.transpose() * m;
  in.az = d.shape_z.transpose() * m;
  in.by = d.shape_y.transpose() * mx;
  in.bz = d.shape_z.transpose() * mx;
  in.myy = d.shape_y.transpose() * m.asDiagonal() * d.shape_y;
  in.mzz = d.shape_z.transpose() * m.asDiagonal() * d.shape_z;
  in.myz = d.shape_y.transpose() * m.asDiagonal() * d.shape_z;
  const VecX ip = b.polar_inertia * w;
  in.polar = ip.sum();
  in.ct = d.shape_t.transpose() * ip;
  in.ctt = d.shape_t.transpose() * ip.asDiagonal() * d.shape_t;
}

// Children first (they follow their parents), so welded chains lump into their top.
void lump_welded_bodies(Model& model) {
  const size_t n = model.bodies.size();
  model.welded.assign(n, 0);
  model.composite.resize(n);
  for (size_t i = 0; i < n; ++i) model.composite[i] = model.bodies[i].rigid;
  for (size_t i = n; i-- > 1;) {
    const Body& b = model.bodies[i];
    const Body& parent = model.bodies[b.parent];
    if (b.flexible || parent.flexible || b.joint != JointType::Fixed) continue;
    model.welded[i] = 1;
    // The child's composite in the parent frame, then the two combined about their centre of mass.
    const RigidProperties& c = model.composite[i];
    RigidProperties& p = model.composite[b.parent];
    const Mat3& rot = b.mount.rotation;
    const Vec3 com_c = b.mount.offset + rot * c.com;
    const double m = p.mass + c.mass;
    const Vec3 com = (p.mass * p.com + c.mass * com_c) / m;
    auto parallel = [](double mass, const Vec3& d) { return mass * (d.squaredNorm() * Mat3::Identity() - d * d.transpose()); };
    p.inertia = p.inertia + parallel(p.mass, p.com - com) + rot * c.inertia * rot.transpose() + parallel(c.mass, com_c - com);
    p.com = com;
    p.mass = m;
  }
}

}  // namespace

int Model::body_index(const std::string& name) const {
  for (size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == name) return static_cast<int>(i);
  throw std::invalid_argument("no body named '" + name + "'");
}

int add_root(Model& model, const std::string& name, JointType joint, const RigidProperties& rigid) {
  if (!model.bodies.empty()) throw std::invalid_argument("body '" + name + "': the model already has a root");
  if (joint == JointType::Revolute) throw std::invalid_argument("body '" + name + "': the root joint must be free or fixed");
  check_rigid("body '" + name + "'", rigid);
  Body b;
  b.name = name;
  b.joint = joint;
  b.rigid = rigid;
  return push_body(model, b);
}

int add_rigid_body(Model& model, const std::string& name, const FrameRef& mount, JointType joint,
                   const Vec3& axis, const RigidProperties& rigid) {
  Body b = joint_body(model, name, mount, joint, axis);
  check_rigid("body '" + name + "'", rigid);
  b.rigid = rigid;
  return push_body(model, b);
}

int add_beam(Model& model, const std::string& name, const FrameRef& mount, JointType joint,
             const Vec3& axis, const BeamProperties& beam) {
  Body b = joint_body(model, name, mount, joint, axis);
  check_beam("body '" + name + "'", beam);
  b.flexible = true;
  b.beam = beam;
  return push_body(model, b);
}

void set_orbit(Model& model, const Orbit& orbit) {
  require_nonnegative("orbit", "rate", orbit.rate);
  require_positive("orbit", "radius", orbit.radius);
  model.orbit = orbit;
  model.finalized = false;
}

void finalize(Model& model) {
  if (model.finalized) return;
  if (model.bodies.empty()) throw std::invalid_argument("model has no bodies");
  int iq = 0, iv = 0;
  model.beams.assign(model.bodies.size(), BeamDiscretization{});
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    Body& b = model.bodies[i];
    b.nq_joint = b.joint == JointType::Free ? 7 : b.joint == JointType::Revolute ? 1 : 0;
    b.nv_joint = b.joint == JointType::Free ? 6 : b.joint == JointType::Revolute ? 1 : 0;
    b.idx_q = iq;
    b.idx_v = iv;
    iq += b.nq_joint;
    iv += b.nv_joint;
    b.n_modes = b.flexible ? b.beam.modes_y + b.beam.modes_z + b.beam.modes_torsion : 0;
    b.idx_modes_q = b.idx_modes_v = -1;
  }
  // Modal coordinates after all joint coordinates (the paper's elastic block b).
  const int shift = iq - iv;
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    Body& b = model.bodies[i];
    if (!b.flexible) continue;
    b.idx_modes_v = iv;
    b.idx_modes_q = iv + shift;
    iv += b.n_modes;
    discretize(b, model.beams[i]);
  }
  model.support.assign(model.bodies.size(), {});
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& b = model.bodies[i];
    std::vector<int>& s = model.support[i];
    if (b.parent >= 0) {
      s = model.support[b.parent];
      const Body& p = model.bodies[b.parent];
      for (int k = 0; k < p.n_modes; ++k) s.push_back(p.idx_modes_v + k);
    }
    for (int k = 0; k < b.nv_joint; ++k) s.push_back(b.idx_v + k);
    std::sort(s.begin(), s.end());
  }
  lump_welded_bodies(model);
  model.mount_modes.assign(model.bodies.size(), StationModes{});
  for (size_t i = 1; i < model.bodies.size(); ++i) {
    const Body& parent = model.bodies[model.bodies[i].parent];
    if (parent.flexible) model.mount_modes[i] = station_modes(parent, model.bodies[i].mount.station);
  }
  model.nv = iv;
  model.nq = iv + shift;
  model.finalized = true;
}

VecX neutral_configuration(const Model& model) {
  if (!model.finalized) throw std::logic_error("neutral_configuration: model not finalized");
  VecX q = VecX::Zero(model.nq);
  if (model.bodies[0].joint == JointType::Free) q[6] = 1.0;  // quaternion (x, y, z, w)
  return q;
}

StationModes station_modes(const Body& body, double station) {
  const BeamProperties& b = body.beam;
  StationModes s;
  s.station = station;
  s.wy.resize(b.modes_y); s.dwy.resize(b.modes_y);
  s.wz.resize(b.modes_z); s.dwz.resize(b.modes_z);
  s.twist.resize(b.modes_torsion);
  for (int i = 0; i < b.modes_y; ++i) {
    const ModeValue m = bending_shape(b.bending_shapes, i + 1, station, b.length);
    s.wy[i] = m.w; s.dwy[i] = m.dw;
  }
  for (int i = 0; i < b.modes_z; ++i) {
    const ModeValue m = bending_shape(b.bending_shapes, i + 1, station, b.length);
    s.wz[i] = m.w; s.dwz[i] = m.dw;
  }
  for (int i = 0; i < b.modes_torsion; ++i) s.twist[i] = torsion_mode(i + 1, station, b.length).w;
  if (b.geometric_stiffening) {
    const int n = gauss_points(b);
    s.hy = slope_products(b, b.modes_y, station, n);
    s.hz = slope_products(b, b.modes_z, station, n);
  }
  return s;
}

double total_mass(const Model& model) {
  double m = 0.0;
  for (const Body& b : model.bodies) m += b.flexible ? b.beam.mass + b.beam.tip_mass : b.rigid.mass;
  return m;
}

void check_state(const Model& model, const VecX& q, const VecX& v) {
  if (q.size() != model.nq)
    throw std::invalid_argument("q has size " + std::to_string(q.size()) + ", expected nq = " + std::to_string(model.nq));
  if (v.size() != model.nv)
    throw std::invalid_argument("v has size " + std::to_string(v.size()) + ", expected nv = " + std::to_string(model.nv));
  for (int i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i])) bad("state", "q[" + std::to_string(i) + "]", q[i], "must be finite");
  for (int i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i])) bad("state", "v[" + std::to_string(i) + "]", v[i], "must be finite");
  if (model.bodies[0].joint == JointType::Free) {
    const double n = q.segment<4>(3).norm();
    if (std::abs(n - 1.0) > 1e-6) bad("state", "|base quaternion q[3:7]|", n, "must be 1");
  }
}

}  // namespace postcapture
