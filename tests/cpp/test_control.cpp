// Feedback-linearization controller (paper Eqs. 26-32): the closed loop against
// the analytic second-order response, the cancellation of the coupling by -c_hat
// checked through forward dynamics, and torque limits.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <stdexcept>
#include <utility>

#include "postcapture/control/control.hpp"
#include "postcapture/algorithm/dynamics.hpp"
#include "postcapture/solver/integrate.hpp"
#include "postcapture/multibody/model.hpp"
#include "test_support.hpp"

namespace pc = postcapture;
using pc::Mat3;
using pc::VecX;
using pc::Vec3;

namespace {

using pc::test::random_rotation;

Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}

pc::RigidProperties random_rigid(std::mt19937& rng, double mass, double inertia) {
  std::uniform_real_distribution<double> u(1.0, 2.0), o(-0.2, 0.2);
  const Mat3 r = random_rotation(rng);
  // Principal moments within a factor 2 of each other satisfy the triangle inequality.
  const Mat3 i = r * (inertia * Vec3(u(rng), u(rng), u(rng))).asDiagonal() * r.transpose();
  return pc::RigidProperties{mass, Vec3(o(rng), o(rng), o(rng)), 0.5 * (i + i.transpose())};
}

pc::BeamProperties random_beam(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.8, 1.2);
  pc::BeamProperties b;
  b.length = 4.0 * u(rng);
  b.mass = 20.0 * u(rng);
  b.ei_y = 3000.0 * u(rng);
  b.ei_z = 2000.0 * u(rng);
  b.gj = 1500.0 * u(rng);
  b.polar_inertia = 0.05 * u(rng);
  b.modes_y = 1;
  b.modes_z = 2;
  b.modes_torsion = 1;
  b.damping_ratio = 0.02;
  return b;
}

// Free base and a chain of three revolute links with random geometry; links 1 and
// 2 are beams when `flexible`, link 3 is a rigid end body.
pc::Model random_arm(unsigned seed, bool flexible, double orbit_rate) {
  std::mt19937 rng(seed);
  pc::Model m;
  pc::add_root(m, "base", pc::JointType::Free, random_rigid(rng, 800.0, 300.0));
  int parent = 0;
  pc::FrameRef mount{0, 0.0, Vec3(1.0, 0.3, 0.5), random_rotation(rng)};
  for (int k = 1; k <= 2; ++k) {
    const std::string name = "link" + std::to_string(k);
    if (flexible) {
      const pc::BeamProperties b = random_beam(rng);
      parent = pc::add_beam(m, name, mount, pc::JointType::Revolute, random_unit(rng), b);
      mount = pc::FrameRef{parent, b.length, Vec3::Zero(), random_rotation(rng)};
    } else {
      pc::RigidProperties r = random_rigid(rng, 20.0, 30.0);
      r.com += Vec3(2.0, 0.0, 0.0);
      parent = pc::add_rigid_body(m, name, mount, pc::JointType::Revolute, random_unit(rng), r);
      mount = pc::FrameRef{parent, 0.0, Vec3(4.0, 0.0, 0.0), random_rotation(rng)};
    }
  }
  pc::add_rigid_body(m, "end", mount, pc::JointType::Revolute, random_unit(rng), random_rigid(rng, 50.0, 20.0));
  pc::set_orbit(m, pc::Orbit{orbit_rate, 6.778e6});
  pc::finalize(m);
  return m;
}

// e(t) of e_ddot + 2 zeta w e_dot + w^2 e = 0 from e(0) = e0, e_dot(0) = r0, and its rate.
struct Response {
  double e, rate;
};
Response second_order(double w, double zeta, double e0, double r0, double t) {
  const double s = zeta * w, decay = std::exp(-s * t);
  if (std::abs(zeta - 1.0) < 1e-12) {
    const double b = r0 + w * e0;
    return {(e0 + b * t) * decay, (b - w * (e0 + b * t)) * decay};
  }
  if (zeta < 1.0) {
    const double wd = w * std::sqrt(1.0 - zeta * zeta), b = (r0 + s * e0) / wd;
    const double c = std::cos(wd * t), sn = std::sin(wd * t);
    return {decay * (e0 * c + b * sn), decay * ((b * wd - s * e0) * c - (e0 * wd + s * b) * sn)};
  }
  const double h = w * std::sqrt(zeta * zeta - 1.0), l1 = -s + h, l2 = -s - h;
  const double a1 = (r0 - l2 * e0) / (l1 - l2), a2 = e0 - a1;
  return {a1 * std::exp(l1 * t) + a2 * std::exp(l2 * t), a1 * l1 * std::exp(l1 * t) + a2 * l2 * std::exp(l2 * t)};
}

Eigen::Quaterniond quat(const Eigen::Vector4d& xyzw) { return Eigen::Quaterniond(xyzw[3], xyzw[0], xyzw[1], xyzw[2]); }
Eigen::Vector4d xyzw(const Eigen::Quaterniond& q) { return Eigen::Vector4d(q.x(), q.y(), q.z(), q.w()); }

// Control error of a state computed here independently of the controller: the
// attitude as Eigen's angle-axis of q_d^-1 q (shortest way), the joints by difference.
VecX measured_error(const pc::Model& m, const pc::ControllerConfig& c, const VecX& q) {
  VecX e(3 + c.joints.size());
  const Eigen::AngleAxisd aa(quat(c.attitude_desired).conjugate() * quat(q.segment<4>(3)).normalized());
  e.head<3>() = aa.angle() * aa.axis();
  for (size_t j = 0; j < c.joints.size(); ++j) e[3 + j] = q[m.bodies[c.joints[j]].idx_q] - c.theta_desired[j];
  return e;
}

// A random state of a free-base model: coordinates, rates and a random attitude.
std::pair<VecX, VecX> random_state(const pc::Model& m, std::mt19937& rng) {
  std::normal_distribution<double> n;
  VecX q(m.nq), v(m.nv);
  for (int i = 0; i < m.nq; ++i) q[i] = 0.05 * n(rng);
  for (int i = 0; i < m.nv; ++i) v[i] = 0.1 * n(rng);
  q.segment<4>(3) = xyzw(Eigen::Quaterniond(random_rotation(rng)));
  return {q, v};
}

pc::IntegratorOptions tight() {
  pc::IntegratorOptions o;
  o.rtol = 1e-11;
  o.atol = 1e-12;
  return o;
}

VecX linspace(double t_end, int n) { return VecX::LinSpaced(n, 0.0, t_end); }

// Simulates the closed loop and compares every controlled coordinate with Eq. 32's
// analytic response from the initial error and rate.
void expect_eq32(const pc::Model& m, const pc::ControllerConfig& c, const VecX& q0, const VecX& v0, double t_end,
                 double tol) {
  pc::FeedbackLinearization ctl(m, c);
  const pc::Trajectory tr = pc::simulate(m, q0, v0, linspace(t_end, 61), tight(), std::ref(ctl));
  const VecX e0 = measured_error(m, c, q0), r0 = v0(ctl.theta());
  for (int k = 0; k < tr.t.size(); ++k) {
    const VecX q = tr.q.row(k).transpose(), v = tr.v.row(k).transpose();
    const VecX e = measured_error(m, c, q), r = v(ctl.theta());
    for (int i = 0; i < ctl.size(); ++i) {
      const Response a = second_order(c.frequency[i], c.damping[i], e0[i], r0[i], tr.t[k]);
      EXPECT_NEAR(e[i], a.e, tol) << "coordinate " << i << " at t = " << tr.t[k];
      EXPECT_NEAR(r[i], a.rate, tol) << "rate " << i << " at t = " << tr.t[k];
    }
  }
}

pc::ControllerConfig config_for(const pc::Model& m, const std::vector<double>& w, const std::vector<double>& z) {
  pc::ControllerConfig c;
  c.joints = {m.body_index("link1"), m.body_index("link2"), m.body_index("end")};
  c.frequency = w;
  c.damping = z;
  c.theta_desired = VecX::Zero(3);
  return c;
}

}  // namespace

// Rigid system: joints (critically and under-damped) and a large attitude error
// (2.5 rad about the body y axis, desired attitude arbitrary) follow Eq. 32 exactly.
TEST(Control, RigidModelFollowsAnalyticResponseLargeAttitudeError) {
  const pc::Model m = random_arm(11, false, 0.0);
  std::mt19937 rng(5);
  pc::ControllerConfig c = config_for(m, {0.9, 0.6, 1.1, 1.3, 0.8, 1.5}, {1.0, 0.3, 0.7, 1.0, 0.2, 1.6});
  c.theta_desired << 0.4, -0.3, 0.2;
  c.attitude_desired = xyzw(Eigen::Quaterniond(random_rotation(rng)));
  VecX q0 = pc::neutral_configuration(m), v0 = VecX::Zero(m.nv);
  q0.segment<4>(3) = xyzw(quat(c.attitude_desired) * Eigen::Quaterniond(Eigen::AngleAxisd(2.5, Vec3::UnitY())));
  q0.tail(3) << -0.5, 0.6, 1.0;
  v0.head<3>() << 0.01, -0.02, 0.005;
  v0[4] = -0.1;
  v0.tail(3) << 0.05, -0.1, 0.2;
  expect_eq32(m, c, q0, v0, 15.0, 1e-8);
}

// Small attitude error about the body x axis, in orbit (gravity gradient in c).
TEST(Control, RigidModelFollowsAnalyticResponseSmallAttitudeErrorInOrbit) {
  const pc::Model m = random_arm(12, false, 0.0011);
  pc::ControllerConfig c = config_for(m, {0.5, 0.7, 0.7, 1.0, 1.0, 1.0}, {0.5, 1.0, 1.0, 0.4, 1.0, 0.9});
  VecX q0 = pc::neutral_configuration(m), v0 = VecX::Zero(m.nv);
  q0.segment<4>(3) = xyzw(Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Vec3::UnitX())));
  q0.tail(3) << 0.1, -0.2, 0.05;
  v0[3] = 0.002;
  expect_eq32(m, c, q0, v0, 15.0, 1e-9);
}

// Flexible links (bending in both planes and torsion), a passive end hinge, in
// orbit: the elimination of b_ddot is exact, so theta still follows Eq. 32 while
// the modes and the passive hinge move, and everything controlled returns to theta_d.
TEST(Control, FlexibleModelReturnsToDesired) {
  const pc::Model m = random_arm(13, true, 0.0011);
  pc::ControllerConfig c;
  c.joints = {m.body_index("link1"), m.body_index("link2")};
  c.frequency = {0.8, 0.8, 0.8, 1.0, 1.2};
  c.damping = {1.0, 0.8, 1.0, 0.7, 1.0};
  c.theta_desired = VecX::Zero(2);
  c.theta_desired << 0.3, -0.6;
  VecX q0 = pc::neutral_configuration(m), v0 = VecX::Zero(m.nv);
  q0.segment<4>(3) = xyzw(Eigen::Quaterniond(Eigen::AngleAxisd(-0.3, Vec3::UnitZ())));
  const pc::Body& l1 = m.bodies[m.body_index("link1")];
  q0[l1.idx_modes_q] = 0.05;  // initial tip deflection
  v0[3 + 2] = 0.02;
  expect_eq32(m, c, q0, v0, 12.0, 1e-8);

  pc::FeedbackLinearization ctl(m, c);
  const pc::Trajectory tr = pc::simulate(m, q0, v0, linspace(40.0, 401), pc::IntegratorOptions{}, std::ref(ctl));
  const VecX qe = tr.q.bottomRows(1).transpose(), ve = tr.v.bottomRows(1).transpose();
  const VecX e = measured_error(m, c, qe);
  EXPECT_LT(e.norm(), 1e-6);
  EXPECT_LT(VecX(ve(ctl.theta())).norm(), 1e-6);
  // The uncontrolled coordinates did move: the test is not of a frozen system.
  const int end_q = m.bodies[m.body_index("end")].idx_q;
  EXPECT_GT((tr.q.col(end_q).array() - q0[end_q]).abs().maxCoeff(), 1e-3);
  double max_mode2 = 0.0;
  const pc::Body& l2 = m.bodies[m.body_index("link2")];
  for (int k = 0; k < l2.n_modes; ++k) max_mode2 = std::max(max_mode2, tr.q.col(l2.idx_modes_q + k).cwiseAbs().maxCoeff());
  EXPECT_GT(max_mode2, 1e-5);
}

// Instantaneous check of Eq. 32 at random states of a flexible system in orbit:
// forward dynamics under the controller's force gives theta_ddot = -D1 theta_dot - D2 e;
// with zero gains tau = -c_hat cancels the coupling exactly (theta_ddot = 0).
TEST(Control, ForwardDynamicsUnderControlSatisfiesEq32) {
  const pc::Model m = random_arm(14, true, 0.0011);
  std::mt19937 rng(3);
  std::normal_distribution<double> n;
  pc::Data data(m);
  for (bool zero_gains : {true, false}) {
    pc::ControllerConfig c = config_for(m, {0.7, 0.9, 1.1, 0.5, 1.3, 0.8}, {1.0, 0.5, 0.3, 0.9, 1.2, 0.1});
    if (zero_gains) c.frequency.assign(6, 0.0);
    c.theta_desired << n(rng), n(rng), n(rng);
    c.attitude_desired = xyzw(Eigen::Quaterniond(random_rotation(rng)));
    pc::FeedbackLinearization ctl(m, c);
    for (int trial = 0; trial < 5; ++trial) {
      const auto [q, v] = random_state(m, rng);
      VecX f = VecX::Constant(m.nv, 7.0);  // stale content must be overwritten
      ctl(0.0, q, v, f);
      EXPECT_TRUE(VecX(f(ctl.b())).isZero(0.0));
      const VecX a_free = pc::forward_dynamics(m, data, q, v, VecX::Zero(m.nv));
      const VecX a = pc::forward_dynamics(m, data, q, v, f);
      const VecX e = measured_error(m, c, q);
      VecX expected(6);
      for (int i = 0; i < 6; ++i)
        expected[i] = -2.0 * c.damping[i] * c.frequency[i] * v[ctl.theta()[i]] - c.frequency[i] * c.frequency[i] * e[i];
      const double scale = 1.0 + VecX(a_free(ctl.theta())).norm();
      EXPECT_LT((VecX(a(ctl.theta())) - expected).norm(), 1e-9 * scale) << "zero gains " << zero_gains;
      // The controller's own error agrees with the independent one.
      EXPECT_LT((ctl.error() - e).norm(), 1e-12);
      // The coupling is real: uncontrolled, theta would accelerate.
      EXPECT_GT(VecX(a_free(ctl.theta())).norm(), 1e-4);
    }
  }
}

// The closed loop's accelerations, from the controller's M and c by elimination,
// are those of the articulated-body forward dynamics under its force, at random
// states of a flexible system in orbit, with torques within their limits and
// saturated; and a closed-loop run follows the run that calls forward dynamics,
// by CVODE and by RK4.
TEST(Control, ClosedLoopAccelerationsAreTheForwardDynamics) {
  const pc::Model m = random_arm(18, true, 0.0011);
  std::mt19937 rng(5);
  pc::Data data(m);
  for (bool limited : {false, true}) {
    pc::ControllerConfig c = config_for(m, {0.7, 0.9, 1.1, 0.5, 1.3, 0.8}, {1.0, 0.5, 0.3, 0.9, 1.2, 0.1});
    c.theta_desired << 0.4, -0.3, 0.2;
    if (limited) c.torque_limit = {2.0, 1.0, std::numeric_limits<double>::infinity(), 0.5, 0.3, 0.2};
    pc::FeedbackLinearization ctl(m, c);
    int saturated = 0;
    for (int trial = 0; trial < 8; ++trial) {
      const auto [q, v] = random_state(m, rng);
      VecX f = VecX::Constant(m.nv, 7.0), a = VecX::Constant(m.nv, 7.0);  // stale content is overwritten
      ctl.closed_loop(0.0, q, v, f, a);
      VecX f_law(m.nv);
      ctl(0.0, q, v, f_law);
      EXPECT_EQ(f, f_law);
      const VecX expected = pc::forward_dynamics(m, data, q, v, f);
      EXPECT_LT((a - expected).norm(), 1e-11 * (1.0 + expected.norm())) << "limited " << limited;
      const VecX tau = f(ctl.theta());
      for (int i = 0; i < ctl.size(); ++i)
        if (limited && std::abs(tau[i]) == c.torque_limit[i]) ++saturated;
    }
    if (limited) EXPECT_GT(saturated, 8) << "the limits were meant to bind";
  }

  pc::ControllerConfig c = config_for(m, std::vector<double>(6, 1.0), std::vector<double>(6, 0.8));
  c.theta_desired << 0.4, -0.3, 0.2;
  c.torque_limit = {50.0, 40.0, 30.0, 5.0, 3.0, 1.0};
  pc::FeedbackLinearization ctl(m, c);
  const VecX q0 = pc::neutral_configuration(m), v0 = VecX::Zero(m.nv), t = linspace(10.0, 21);
  pc::IntegratorOptions rk4;
  rk4.integrator = pc::Integrator::RK4;
  rk4.step = 5e-3;
  for (const pc::IntegratorOptions& o : {tight(), rk4}) {
    const pc::Trajectory by_dynamics = pc::simulate(m, q0, v0, t, o, std::ref(ctl));
    const pc::Trajectory closed = pc::simulate_closed_loop(
        m, q0, v0, t, o,
        [&](double tt, const VecX& q, const VecX& v, VecX& f, VecX& a) { ctl.closed_loop(tt, q, v, f, a); });
    const bool is_rk4 = o.integrator == pc::Integrator::RK4;
    EXPECT_LT((closed.q - by_dynamics.q).cwiseAbs().maxCoeff(), 1e-8) << "RK4 " << is_rk4;
    EXPECT_LT((closed.v - by_dynamics.v).cwiseAbs().maxCoeff(), 1e-8) << "RK4 " << is_rk4;
    EXPECT_NEAR(closed.work[20], by_dynamics.work[20], 1e-8 * std::abs(by_dynamics.work[20])) << "RK4 " << is_rk4;
    EXPECT_GT(std::abs(by_dynamics.work[20]), 1e-3);
  }
  EXPECT_THROW(pc::simulate_closed_loop(m, q0, v0, t, tight(), pc::ClosedLoopLaw{}), std::invalid_argument);
}

// At rest in free space, undeformed, at theta_d: c = 0, so tau = 0 for any gains.
// Deformed or in orbit c_hat != 0, and tau = -c_hat is what holds theta still.
TEST(Control, ZeroErrorTorqueVanishesOnlyWithoutCoupling) {
  for (double rate : {0.0, 0.0011}) {
    const pc::Model m = random_arm(15, true, rate);
    pc::ControllerConfig c = config_for(m, std::vector<double>(6, 1.0), std::vector<double>(6, 0.7));
    c.theta_desired << 0.2, -0.4, 0.9;
    c.attitude_desired = Eigen::Vector4d(0.1, -0.2, 0.3, 0.9).normalized();
    VecX q = pc::neutral_configuration(m);
    q.segment<4>(3) = c.attitude_desired;
    for (size_t j = 0; j < c.joints.size(); ++j) q[m.bodies[c.joints[j]].idx_q] = c.theta_desired[j];
    const VecX v = VecX::Zero(m.nv);
    pc::FeedbackLinearization ctl(m, c);
    const VecX tau = ctl.torque(q, v);
    EXPECT_LT(ctl.error().norm(), 1e-15);
    if (rate == 0.0) {
      EXPECT_LT(tau.norm(), 1e-12) << tau.transpose();
    } else {
      EXPECT_GT(tau.norm(), 1e-6) << "gravity gradient must be compensated";
    }
    // Deform a link: elastic forces couple into theta unless compensated.
    VecX qd = q;
    qd[m.bodies[m.body_index("link1")].idx_modes_q] = 0.02;
    VecX f(m.nv);
    ctl(0.0, qd, v, f);
    EXPECT_GT(VecX(f(ctl.theta())).norm(), 1e-3);
    pc::Data data(m);
    const VecX a = pc::forward_dynamics(m, data, qd, v, f);
    EXPECT_LT(VecX(a(ctl.theta())).norm(), 1e-10);
  }
}

// Torque limits: every applied torque along a saturated manoeuvre is within its
// limit, the limits are reached, and a limited torque is the clamp of the
// unlimited one at the same state.
TEST(Control, TorqueLimitsRespected) {
  const pc::Model m = random_arm(16, true, 0.0);
  pc::ControllerConfig c = config_for(m, std::vector<double>(6, 2.0), std::vector<double>(6, 1.0));
  c.theta_desired << 1.0, -1.0, 0.5;
  pc::ControllerConfig unlimited = c;
  c.torque_limit = {50.0, 40.0, 30.0, 5.0, 3.0, std::numeric_limits<double>::infinity()};
  pc::FeedbackLinearization ctl(m, c), free_ctl(m, unlimited);
  VecX q0 = pc::neutral_configuration(m), v0 = VecX::Zero(m.nv);
  q0.segment<4>(3) = xyzw(Eigen::Quaterniond(Eigen::AngleAxisd(0.5, Vec3(1, 1, 0).normalized())));
  int calls = 0;
  const pc::ForceLaw law = [&](double t, const VecX& q, const VecX& v, VecX& f) {
    ctl(t, q, v, f);
    ++calls;
    for (int i = 0; i < ctl.size(); ++i) EXPECT_LE(std::abs(f[ctl.theta()[i]]), c.torque_limit[i]);
  };
  pc::IntegratorOptions o;
  o.integrator = pc::Integrator::RK4;
  o.step = 2e-3;
  const pc::Trajectory tr = pc::simulate(m, q0, v0, linspace(5.0, 51), o, law);
  EXPECT_GT(calls, 0);
  VecX reached = VecX::Zero(ctl.size());
  for (int k = 0; k < tr.t.size(); ++k) {
    const VecX q = tr.q.row(k).transpose(), v = tr.v.row(k).transpose();
    const VecX tau = ctl.torque(q, v), raw = free_ctl.torque(q, v);
    for (int i = 0; i < ctl.size(); ++i) {
      EXPECT_EQ(tau[i], std::clamp(raw[i], -c.torque_limit[i], c.torque_limit[i]));
      reached[i] = std::max(reached[i], std::abs(tau[i]) / c.torque_limit[i]);
    }
  }
  for (int i = 0; i < 5; ++i) EXPECT_EQ(reached[i], 1.0) << "limit " << i << " never reached";
}

TEST(Control, InvalidConfigurationsAreRejected) {
  const pc::Model m = random_arm(17, true, 0.0);
  const pc::ControllerConfig good = config_for(m, std::vector<double>(6, 1.0), std::vector<double>(6, 1.0));
  auto rejects = [&](const std::function<void(pc::ControllerConfig&)>& edit, const std::string& field) {
    pc::ControllerConfig c = good;
    edit(c);
    try {
      pc::FeedbackLinearization ctl(m, c);
      ADD_FAILURE() << "accepted a bad " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  rejects([](pc::ControllerConfig& c) { c.joints[1] = 99; }, "joints[1]");
  rejects([](pc::ControllerConfig& c) { c.joints[0] = 0; }, "joints[0]");  // the free root
  rejects([](pc::ControllerConfig& c) { c.joints[2] = c.joints[0]; }, "joints[2]");
  rejects([](pc::ControllerConfig& c) { c.frequency.pop_back(); }, "frequency size");
  rejects([](pc::ControllerConfig& c) { c.damping[4] = -0.1; }, "damping[4]");
  rejects([](pc::ControllerConfig& c) { c.frequency[0] = NAN; }, "frequency[0]");
  rejects([](pc::ControllerConfig& c) { c.theta_desired = VecX::Zero(2); }, "theta_desired size");
  rejects([](pc::ControllerConfig& c) { c.attitude_desired.setZero(); }, "attitude_desired");
  rejects([](pc::ControllerConfig& c) { c.torque_limit = {1, 1, 1, 1, 1, 0}; }, "torque_limit[5]");
  rejects([](pc::ControllerConfig& c) { c.torque_limit = {1, 1}; }, "torque_limit size");
  rejects([](pc::ControllerConfig& c) { c.joints.clear(); c.control_attitude = false; c.frequency.clear(); }, "nothing to control");

  pc::Model fixed;
  pc::add_root(fixed, "base", pc::JointType::Fixed, pc::RigidProperties{1.0, Vec3::Zero(), Mat3::Identity()});
  pc::finalize(fixed);
  pc::ControllerConfig att;
  att.frequency = {1, 1, 1};
  att.damping = {1, 1, 1};
  EXPECT_THROW(pc::FeedbackLinearization(fixed, att), std::invalid_argument);
}
