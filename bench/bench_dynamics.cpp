// Timing of M(q), forward dynamics and a 100 s simulation of the paper's scenario-1
// system (base, two flexible links with one mode each, rigid end-effector link with
// the payload welded to it), beside Pinocchio's crba and aba on the rigid version
// of the same chain, and of forward dynamics with geometric stiffening against the
// linear beams, measured in the same run in CPU time. Built and run by
// bench_dynamics.py.
#include <chrono>
#include <cstdio>

#include <pinocchio/algorithm/aba.hpp>
#include <pinocchio/algorithm/crba.hpp>

#include "bench_support.hpp"
#include "postcapture/algorithm/dynamics.hpp"
#include "postcapture/solver/integrate.hpp"

using namespace postcapture;

namespace {

struct Link {
  double length, mass;
};
const Link kLink{8.13, 20.0};
const double kEI = 881.0;

// The arm in the orbital x-z plane, joints about y.
Model arm(bool flexible, bool stiffening = true) {
  Model m;
  add_root(m, "spacecraft", JointType::Free, RigidProperties{10000.0, Vec3::Zero(), Vec3(40000, 40000, 40000).asDiagonal()});
  const Mat3 rod = Vec3(0.0, kLink.mass * kLink.length * kLink.length / 12.0, kLink.mass * kLink.length * kLink.length / 12.0).asDiagonal();
  int parent = 0;
  Vec3 offset(2.0, 0.0, 0.0);
  for (int i = 0; i < 2; ++i) {
    const FrameRef mount{parent, parent == 0 ? 0.0 : kLink.length, parent == 0 ? offset : Vec3::Zero(), Mat3::Identity()};
    if (flexible) {
      BeamProperties b;
      b.length = kLink.length;
      b.mass = kLink.mass;
      b.ei_y = b.ei_z = kEI;
      b.modes_z = 1;
      b.damping_ratio = 0.02;
      b.geometric_stiffening = stiffening;
      parent = add_beam(m, "link" + std::to_string(i + 1), mount, JointType::Revolute, Vec3::UnitY(), b);
    } else {
      const FrameRef rigid_mount{parent, 0.0, parent == 0 ? offset : Vec3(kLink.length, 0, 0), Mat3::Identity()};
      parent = add_rigid_body(m, "link" + std::to_string(i + 1), rigid_mount, JointType::Revolute, Vec3::UnitY(),
                              RigidProperties{kLink.mass, Vec3(kLink.length / 2, 0, 0), rod + Mat3::Identity() * 1e-6});
    }
  }
  const FrameRef ee_mount{parent, kLink.length, flexible ? Vec3::Zero() : Vec3(kLink.length, 0, 0), Mat3::Identity()};
  const int ee = add_rigid_body(m, "end_effector", ee_mount, JointType::Revolute, Vec3::UnitY(),
                                RigidProperties{5.0, Vec3(0.5, 0, 0), Vec3(0.01, 0.4, 0.4).asDiagonal()});
  add_rigid_body(m, "payload", FrameRef{ee, 0.0, Vec3(2.0, 0, 0), Mat3::Identity()}, JointType::Fixed, Vec3::UnitY(),
                 RigidProperties{1000.0, Vec3::Zero(), Vec3(500, 500, 500).asDiagonal()});
  finalize(m);
  return m;
}

}  // namespace

int main() {
  const Model flex = arm(true), rigid = arm(false), linear = arm(true, false);
  Data fd(flex), rd(rigid), ld(linear);
  VecX q = neutral_configuration(flex), v = VecX::Zero(flex.nv), f = VecX::Zero(flex.nv);
  q[7] = 0.3; q[8] = 1.2; q[9] = -0.8;
  v.setConstant(0.01);
  VecX qr = neutral_configuration(rigid), vr = VecX::Constant(rigid.nv, 0.01), fr = VecX::Zero(rigid.nv);
  qr.segment(7, 3) = q.segment(7, 3);

  const pinocchio::Model pm = bench::to_pinocchio(rigid);
  pinocchio::Data pd(pm);
  // Pinocchio's free-flyer velocity is in body axes; at identity attitude the two agree.
  const std::vector<double> t = bench::microseconds({
      [&] { pinocchio::crba(pm, pd, qr); }, [&] { pinocchio::aba(pm, pd, qr, vr, fr); },
      [&] { mass_matrix(flex, fd, q); }, [&] { forward_dynamics(flex, fd, q, v, f); },
      [&] { forward_dynamics(rigid, rd, qr, vr, fr); }, [&] { forward_dynamics(linear, ld, q, v, f); },
      [&] { dense_forward_dynamics(flex, fd, q, v, f); }, [&] { articulated_forward_dynamics(flex, fd, q, v, f); }});
  const double t_crba = t[0], t_aba = t[1], t_m = t[2], t_fd = t[3], t_fd_rigid = t[4], t_fd_linear = t[5];
  const double t_dense = t[6], t_articulated = t[7];

  // Wall time of a 100 s simulation with 0.1 s outputs at a given tolerance, best of five.
  auto simulation_seconds = [&](double rtol, double atol) {
    IntegratorOptions o;
    o.rtol = rtol;
    o.atol = atol;
    double best = 1e300;
    for (int run = 0; run < 5; ++run) {
      const auto t0 = std::chrono::steady_clock::now();
      simulate(flex, q, v, VecX::LinSpaced(1001, 0.0, 100.0), o);
      best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return best;
  };
  const double wall8 = simulation_seconds(1e-8, 1e-10), wall6 = simulation_seconds(1e-6, 1e-8);

  std::printf("scenario-1 arm: nv = %d (flexible), %d (rigid)\n", flex.nv, rigid.nv);
  std::printf("%-44s %10.3f us\n", "postcapture mass_matrix (flexible)", t_m);
  std::printf("%-44s %10.3f us\n", "postcapture forward_dynamics (flexible)", t_fd);
  std::printf("%-44s %10.3f us\n", "postcapture dense solve (flexible)", t_dense);
  std::printf("%-44s %10.3f us\n", "postcapture articulated recursion (flexible)", t_articulated);
  std::printf("%-44s %10.3f us\n", "postcapture forward_dynamics (linear beams)", t_fd_linear);
  std::printf("%-44s %10.3f us\n", "postcapture forward_dynamics (rigid chain)", t_fd_rigid);
  std::printf("%-44s %10.3f us\n", "pinocchio crba (rigid chain)", t_crba);
  std::printf("%-44s %10.3f us\n", "pinocchio aba (rigid chain)", t_aba);
  std::printf("%-44s %10.2f\n", "ratio forward_dynamics(flexible) / aba", t_fd / t_aba);
  std::printf("%-44s %10.2f\n", "ratio mass_matrix(flexible) / crba", t_m / t_crba);
  std::printf("%-44s %10.2f\n", "ratio forward_dynamics stiffened / linear", t_fd / t_fd_linear);
  std::printf("%-44s %10.1f ms (real-time factor %.0f)\n", "100 s simulation (CVODE Adams, rtol 1e-8)", 1e3 * wall8, 100.0 / wall8);
  std::printf("%-44s %10.1f ms (real-time factor %.0f)\n", "100 s simulation (CVODE Adams, rtol 1e-6)", 1e3 * wall6, 100.0 / wall6);
  return 0;
}
