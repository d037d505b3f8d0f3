// Cost of forward dynamics against the size of the system: a free base with a
// chain of N flexible links (N = 1 ... 32; 1 and 4 modes per link), and a tree (a
// base with a 3-link flexible arm and 4 flexible appendages of 4 modes each),
// by the dense assembly and by the articulated-body recursion, beside Pinocchio's
// aba on the rigid counterpart (same joints, bodies' masses and inertias as
// rigid bodies; a fixed appendage's mass lumped into the base). CPU time,
// interleaved windows. Prints a table and writes it as CSV to the path given as
// the first argument. Built and run by bench_dynamics.py.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <Eigen/Geometry>
#include <pinocchio/algorithm/aba.hpp>

#include "bench_support.hpp"
#include "postcapture/algorithm/dynamics.hpp"

using namespace postcapture;

namespace {

const double kLength = 2.0, kMass = 10.0, kEI = 500.0;

BeamProperties link_beam(int modes) {
  BeamProperties b;
  b.length = kLength;
  b.mass = kMass;
  b.ei_y = b.ei_z = kEI;
  b.gj = kEI;
  b.polar_inertia = 0.01;
  b.modes_z = (modes + 1) / 2;
  b.modes_y = modes / 2;
  b.damping_ratio = 0.01;
  return b;
}

RigidProperties link_rigid() {
  const double i = kMass * kLength * kLength / 12.0;
  return RigidProperties{kMass, Vec3(kLength / 2, 0, 0), Vec3(0.01 * kLength, i, i).asDiagonal()};
}

// Joint axes alternate between y and z, so that the chain moves in 3D.
Vec3 axis(int k) { return k % 2 ? Vec3::UnitZ() : Vec3::UnitY(); }

int add_link(Model& m, int parent, int k, int modes, const Vec3& offset) {
  const std::string name = "link" + std::to_string(k);
  const bool on_beam = parent > 0 && modes > 0;
  if (modes > 0)
    return add_beam(m, name, FrameRef{parent, on_beam ? kLength : 0.0, offset, Mat3::Identity()},
                    JointType::Revolute, axis(k), link_beam(modes));
  return add_rigid_body(m, name, FrameRef{parent, 0.0, offset, Mat3::Identity()}, JointType::Revolute, axis(k),
                        link_rigid());
}

// A free base with a chain of n links and `appendages` links fixed to the base;
// modes = 0: the rigid counterpart.
Model system(int n, int modes, int appendages) {
  Model m;
  add_root(m, "base", JointType::Free, RigidProperties{1000.0, Vec3::Zero(), Vec3(500, 500, 500).asDiagonal()});
  int parent = 0;
  for (int k = 1; k <= n; ++k) {
    const Vec3 offset = parent == 0 ? Vec3(1.0, 0, 0) : modes > 0 ? Vec3::Zero() : Vec3(kLength, 0, 0);
    parent = add_link(m, parent, k, modes, offset);
  }
  for (int k = 0; k < appendages; ++k) {
    const Mat3 r = Eigen::AngleAxisd(0.5 * M_PI * (k + 1), Vec3::UnitX()).toRotationMatrix() *
                   Eigen::AngleAxisd(0.5 * M_PI, Vec3::UnitZ()).toRotationMatrix();
    const FrameRef mount{0, 0.0, r * Vec3(1.0, 0, 0), r};
    const std::string name = "appendage" + std::to_string(k);
    if (modes > 0) add_beam(m, name, mount, JointType::Fixed, Vec3::UnitZ(), link_beam(modes));
    else add_rigid_body(m, name, mount, JointType::Fixed, Vec3::UnitZ(), link_rigid());
  }
  finalize(m);
  return m;
}

struct Row {
  std::string system;
  int n, modes, nv;
  double dense, articulated, automatic, aba;
};

Row measure(const std::string& system, int n, int modes, const Model& flex, const Model& rigid) {
  Data fd(flex);
  VecX q = neutral_configuration(flex), v = VecX::Constant(flex.nv, 0.01), f = VecX::Zero(flex.nv);
  for (int i = 7; i < flex.nq; ++i) q[i] = 0.05 * std::sin(i);
  const pinocchio::Model pm = bench::to_pinocchio(rigid);
  pinocchio::Data pd(pm);
  Eigen::VectorXd qr = pinocchio::neutral(pm), vr = Eigen::VectorXd::Constant(pm.nv, 0.01), fr = Eigen::VectorXd::Zero(pm.nv);
  for (int i = 7; i < pm.nq; ++i) qr[i] = 0.05 * std::sin(i);
  const auto t = bench::microseconds({[&] { dense_forward_dynamics(flex, fd, q, v, f); },
                                      [&] { articulated_forward_dynamics(flex, fd, q, v, f); },
                                      [&] { forward_dynamics(flex, fd, q, v, f); },
                                      [&] { pinocchio::aba(pm, pd, qr, vr, fr); }},
                                     5);
  return Row{system, n, modes, flex.nv, t[0], t[1], t[2], t[3]};
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<Row> rows;
  for (int modes : {1, 4})
    for (int n : {1, 2, 4, 8, 16, 32})
      rows.push_back(measure("chain", n, modes, system(n, modes, 0), system(n, 0, 0)));
  rows.push_back(measure("tree", 7, 4, system(3, 4, 4), system(3, 0, 4)));
  std::printf("%-6s %3s %6s %4s %10s %12s %10s %8s %12s\n", "system", "N", "modes", "nv", "dense us", "articulated",
              "aba us", "auto/aba", "dense/artic");
  for (const Row& r : rows)
    std::printf("%-6s %3d %6d %4d %10.2f %12.2f %10.2f %8.2f %12.2f\n", r.system.c_str(), r.n, r.modes, r.nv, r.dense,
                r.articulated, r.aba, r.automatic / r.aba, r.dense / r.articulated);
  if (argc > 1) {
    std::ofstream csv(argv[1]);
    csv << "system,links,modes,nv,dense_us,articulated_us,forward_dynamics_us,aba_us\n";
    for (const Row& r : rows)
      csv << r.system << ',' << r.n << ',' << r.modes << ',' << r.nv << ',' << r.dense << ',' << r.articulated << ','
          << r.automatic << ',' << r.aba << '\n';
  }
  return 0;
}
