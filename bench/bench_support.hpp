// Timing in CPU time with interleaved windows, and a rigid postcapture Model as a
// Pinocchio model, for the benchmarks built against Pinocchio (bench_dynamics.py).
#pragma once

#include <algorithm>
#include <ctime>
#include <functional>
#include <vector>

#include <pinocchio/multibody.hpp>

#include "postcapture/multibody/model.hpp"

namespace bench {

inline double cpu_seconds() {
  timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// Calls per timing window of at least 0.1 s of CPU time.
inline int calls_per_window(const std::function<void()>& f) {
  for (int n = 1;; n *= 4) {
    const double t0 = cpu_seconds();
    for (int i = 0; i < n; ++i) f();
    if (cpu_seconds() - t0 >= 0.1) return n;
  }
}

// Best of `windows` windows (CPU time per call, us) of each function, the windows
// of the functions interleaved so that a disturbance of the machine hits them alike.
inline std::vector<double> microseconds(const std::vector<std::function<void()>>& fs, int windows = 7) {
  std::vector<int> n;
  for (const auto& f : fs) n.push_back(calls_per_window(f));
  std::vector<double> best(fs.size(), 1e300);
  for (int window = 0; window < windows; ++window)
    for (size_t k = 0; k < fs.size(); ++k) {
      const double t0 = cpu_seconds();
      for (int i = 0; i < n[k]; ++i) fs[k]();
      best[k] = std::min(best[k], 1e6 * (cpu_seconds() - t0) / n[k]);
    }
  return best;
}

// The same tree in Pinocchio, without gravity: a free-flyer or fixed root,
// revolute joints about their axes (Pinocchio's specialized joint where the
// axis is a coordinate axis), fixed bodies appended to their parent's joint.
inline pinocchio::Model to_pinocchio(const postcapture::Model& rigid) {
  using postcapture::JointType;
  pinocchio::Model pm;
  pm.gravity.setZero();
  std::vector<pinocchio::JointIndex> joint(rigid.bodies.size());
  std::vector<pinocchio::SE3> in_joint(rigid.bodies.size(), pinocchio::SE3::Identity());  // body frame in its joint's
  for (size_t i = 0; i < rigid.bodies.size(); ++i) {
    const postcapture::Body& b = rigid.bodies[i];
    const pinocchio::Inertia inertia(b.rigid.mass, b.rigid.com, b.rigid.inertia);
    if (b.parent < 0) {
      joint[i] = b.joint == JointType::Free
                     ? pm.addJoint(0, pinocchio::JointModelFreeFlyer(), pinocchio::SE3::Identity(), b.name)
                     : 0;
    } else {
      const pinocchio::SE3 placement = in_joint[b.parent] * pinocchio::SE3(b.mount.rotation, b.mount.offset);
      if (b.joint == JointType::Revolute && b.axis == postcapture::Vec3::UnitX()) {
        joint[i] = pm.addJoint(joint[b.parent], pinocchio::JointModelRX(), placement, b.name);
      } else if (b.joint == JointType::Revolute && b.axis == postcapture::Vec3::UnitY()) {
        joint[i] = pm.addJoint(joint[b.parent], pinocchio::JointModelRY(), placement, b.name);
      } else if (b.joint == JointType::Revolute && b.axis == postcapture::Vec3::UnitZ()) {
        joint[i] = pm.addJoint(joint[b.parent], pinocchio::JointModelRZ(), placement, b.name);
      } else if (b.joint == JointType::Revolute) {
        joint[i] = pm.addJoint(joint[b.parent], pinocchio::JointModelRevoluteUnaligned(b.axis), placement, b.name);
      } else {
        joint[i] = joint[b.parent];
        in_joint[i] = placement;
      }
    }
    pm.appendBodyToJoint(joint[i], inertia, in_joint[i]);
  }
  return pm;
}

}  // namespace bench
