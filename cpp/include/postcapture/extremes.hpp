// Peaks and crossings of a run from the continuous solution: every point the
// integrator's observer sees (StepObserver), not the output samples, so that
// they do not move with the output rate.
#pragma once

#include <vector>

#include "postcapture/data.hpp"
#include "postcapture/model.hpp"

namespace postcapture {

struct Extremes {
  std::vector<int> flexible_bodies;  // body indices, in model order
  VecX peak_root_moment;             // per flexible body: max of hypot(bending toward y, toward z), N m
  // Row k, column b: that maximum over (t_out[k-1], t_out[k]] (row 0: at t_out[0]),
  // so that a peak over any window of outputs comes from the continuous solution.
  MatX root_moment_envelope;
  VecX peak_tip_deflection;          // per flexible body: max of hypot(tip y, tip z), m
  Vec3 attitude_excursion = Vec3::Zero();  // max |pitch, roll, yaw - their initial values|, rad
  std::vector<int> joints;           // revolute bodies, in model order
  VecX joint_excursion;              // per joint: max |angle - initial angle|, rad
  Vec3 peak_base_torque = Vec3::Zero();  // max |applied base torque| per body axis, N m
  VecX peak_joint_torque;            // per joint, N m
  // The elbow (the first revolute flexible body on a flexible parent): its passages
  // through a singular arm, where sin(angle) changes sign (straight at 0, folded at
  // 180 deg), at times interpolated between the observed points.
  int elbow = -1;
  std::vector<double> straight_times, folded_times;
  double min_abs_sin_elbow = 1.0, t_min_abs_sin_elbow = 0.0;
  double applied_work = 0.0;         // J: integral of applied . v (trapezoidal over the observed points)
  // The validity envelope: the largest joint rate (rad/s) and tip deflection per
  // length of each flexible body, and the largest rise of the Jacobi integral over
  // its initial value (J) with its time.
  VecX peak_joint_rate;
  VecX peak_deflection_per_length;
  double jacobi_initial = 0.0, jacobi_rise = 0.0, t_jacobi_rise = 0.0;
  long samples = 0;                  // points observed
};

// Accumulates Extremes over observed states; `applied` is the generalized force
// acting at that state (empty: none).
class ExtremesTracker {
 public:
  // t_out: the output times whose intervals root_moment_envelope bins by (empty:
  // no envelope, as for a streamed run).
  ExtremesTracker(const Model& model, const VecX& t_out);
  void observe(double t, const VecX& q, const VecX& v, const VecX& applied);
  const Extremes& result() const { return e_; }

 private:
  const Model& model_;
  const VecX t_out_;
  Eigen::Index row_ = 0;  // the envelope row of the latest observed time
  Data data_;
  Extremes e_;
  Vec3 attitude0_ = Vec3::Zero();
  VecX angle0_;
  double t_prev_ = 0.0, sin_prev_ = 0.0, power_prev_ = 0.0;
};

}  // namespace postcapture
