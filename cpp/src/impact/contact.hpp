// Kinematics and mass matrices of both sides of an impact at the contact, shared
// by the KKT solve, the paper's closed forms and the capture (not public).
#pragma once

#include <string>

#include "postcapture/multibody/data.hpp"
#include "postcapture/impact/impact.hpp"

namespace postcapture::detail {

struct ContactKinematics {
  FrameState chaser, payload;  // the two contact frames
  // 6 x nv Jacobians (rows: linear; angular, orbital axes) of the contact point:
  // the payload's contact frame, and the chaser material point at its origin.
  Mat6X jc, jp;
  MatX mc, mp;                 // mass matrices
};

// Validates both sides (finalized models, state sizes, contact frames) and
// evaluates their contact kinematics and mass matrices.
ContactKinematics contact_kinematics(const ImpactBody& chaser, const ImpactBody& payload);

// Kinetic energies of both sides before and after (from the pre-impact states and
// r.v_chaser, r.v_payload) into r.
void fill_kinetic_energies(const ContactKinematics& k, const ImpactBody& chaser, const ImpactBody& payload,
                           ImpactResult& r);

// Rank of a by its singular values, relative to the largest one.
int numerical_rank(const MatX& a, double relative_tolerance);

}  // namespace postcapture::detail
