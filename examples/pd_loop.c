/* A 100 Hz flight-software-style loop around the postcapture C API: capture
 * with the hard impact, then hold the base attitude and the arm joints at their
 * values at capture with an external PD law. The dynamics run at 1 ms RK4 steps;
 * the torques are held over each 10 ms control period.
 *
 *   pd_loop SCENARIO.toml [seconds]
 *
 * Exits with 1 if an API call fails or the loop does not damp the joint rates
 * the impact left (a decentralized PD on these floppy, coupled links regulates
 * the angles only loosely; see the feedback-linearization controller for that).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "postcapture/postcapture.h"

#define MAX_JOINTS 16
#ifndef KP_JOINT
#define KP_JOINT 100.0
#define KD_JOINT 2000.0
#define KP_BASE 400.0
#define KD_BASE 8000.0
#endif

static int check(pc_status s, const char* call) {
  if (s != PC_OK) fprintf(stderr, "%s failed (%d): %s\n", call, (int)s, pc_last_error());
  return s == PC_OK;
}

int main(int argc, char** argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: %s SCENARIO.toml [seconds]\n", argv[0]);
    return 2;
  }
  const double duration = argc > 2 ? atof(argv[2]) : 30.0;
  const double control_period = 0.01, dt = 0.001;
  /* PD gains. The booms are very flexible (EI = 881 N m^2 in scenario 1): joint
   * torques must stay in the tens of N m (the paper's peak is ~40 N m), so the
   * loop is slow and mainly damps the rates the impact left. */
  const double kp_joint = KP_JOINT, kd_joint = KD_JOINT;
  const double kp_base = KP_BASE, kd_base = KD_BASE;

  pc_sim* sim = NULL;
  if (!check(pc_create_from_file(argv[1], &sim), "pc_create_from_file")) return 1;
  if (!check(pc_capture(sim, "hard", NULL), "pc_capture")) return 1;
  pc_sizes n;
  if (!check(pc_get_sizes(sim, &n), "pc_get_sizes") || n.n_joints > MAX_JOINTS) return 1;

  double theta0[MAX_JOINTS], theta[MAX_JOINTS], rate[MAX_JOINTS], tau[MAX_JOINTS];
  double att0[3], att[3], base_tau[3];
  double* q = malloc(sizeof(double) * (size_t)n.nq);
  double* v = malloc(sizeof(double) * (size_t)n.nv);
  if (!q || !v) return 1;
  if (!check(pc_get_joint_angles(sim, theta0, (size_t)n.n_joints), "pc_get_joint_angles") ||
      !check(pc_get_base_attitude(sim, att0), "pc_get_base_attitude"))
    return 1;

  double peak = 0.0, final_error = 0.0, rate0 = 0.0, rate_end = 0.0;
  const int periods = (int)(duration / control_period + 0.5);
  const int steps = (int)(control_period / dt + 0.5);
  printf("%8s %12s %12s %12s\n", "t", "max|dtheta|", "|dpitch|", "max|tau|");
  for (int k = 0; k <= periods; ++k) {
    /* Sense. */
    if (!check(pc_get_joint_angles(sim, theta, (size_t)n.n_joints), "pc_get_joint_angles") ||
        !check(pc_get_joint_rates(sim, rate, (size_t)n.n_joints), "pc_get_joint_rates") ||
        !check(pc_get_base_attitude(sim, att), "pc_get_base_attitude") ||
        !check(pc_get_state(sim, q, (size_t)n.nq, v, (size_t)n.nv), "pc_get_state"))
      return 1;
    /* Control: PD on every joint (the passive ones get 0), and on the base pitch
     * with its body rate v[4] (planar motion about the orbit normal). */
    double err = 0.0, tau_max = 0.0, rate_max = 0.0;
    for (int j = 0; j < n.n_joints; ++j) {
      const char* name = NULL;
      pc_joint_name(sim, j, &name);
      const int passive = strcmp(name, "appendage") == 0;
      tau[j] = passive ? 0.0 : -kp_joint * (theta[j] - theta0[j]) - kd_joint * rate[j];
      if (!passive && fabs(theta[j] - theta0[j]) > err) err = fabs(theta[j] - theta0[j]);
      if (!passive && fabs(rate[j]) > rate_max) rate_max = fabs(rate[j]);
      if (fabs(tau[j]) > tau_max) tau_max = fabs(tau[j]);
    }
    base_tau[0] = 0.0;
    base_tau[1] = -kp_base * (att[0] - att0[0]) - kd_base * v[4];
    base_tau[2] = 0.0;
    if (err > peak) peak = err;
    final_error = err;
    if (k == 0) rate0 = rate_max;
    rate_end = rate_max;
    if (k % 200 == 0) printf("%8.2f %12.3e %12.3e %12.3e\n", k * control_period, err, fabs(att[0] - att0[0]), tau_max);
    if (k == periods) break;
    /* Actuate for one control period. */
    for (int i = 0; i < steps; ++i)
      if (!check(pc_step(sim, dt, tau, (size_t)n.n_joints, base_tau), "pc_step")) return 1;
  }
  free(q);
  free(v);
  pc_destroy(sim);
  printf("joint error: peak %.3e rad, final %.3e rad; max joint rate: after capture %.3e rad/s, final %.3e rad/s\n",
         peak, final_error, rate0, rate_end);
  if (!(rate_end < 0.2 * rate0)) {
    fprintf(stderr, "the PD loop did not damp the joint rates\n");
    return 1;
  }
  return 0;
}
