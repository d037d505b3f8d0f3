// Impact between two multibody systems at their contact frames (paper Eqs. 2-25):
// the post-impact generalized velocities from the pre-impact ones, with the
// configurations frozen during the impact.
#pragma once

#include <string>

#include "postcapture/multibody/data.hpp"
#include "postcapture/multibody/model.hpp"

namespace postcapture {

enum class ContactModel {
  Weld,   // 6 constraint rows: equal linear and angular velocity (default, rigid capture)
  Point,  // 3 rows: equal contact-point velocity, force impulse only (paper Eqs. 18-25)
};

struct ImpactOptions {
  ContactModel contact = ContactModel::Weld;
  // Flexible impact: a side's elastic coordinates take part. Rigid impact: they
  // are held during the impact only (their columns leave the solve) and their
  // rates pass through unchanged.
  bool flexible_chaser = true;
  bool flexible_payload = true;
  // Newton's restitution e in [0, 1] for a frictionless point contact along
  // `normal` (orbital axes, pointing from the chaser into the payload); < 0 means
  // plastic capture with the contact model above. A contact that is not closing
  // along the normal receives no impulse.
  double restitution = -1.0;
  Vec3 normal = Vec3::UnitX();
  // Rank tolerance on the singular values of the stacked contact Jacobian,
  // relative to the largest one.
  double rank_tolerance = 1e-9;
};

// One side of the impact: a finalized system, its state (both sides' q in the
// same orbital frame), and the frame where it is touched.
struct ImpactBody {
  const Model* model = nullptr;
  VecX q, v;
  FrameRef contact;
};

// The contact point is the origin of the payload's contact frame; the chaser is
// touched at its material point that coincides with it (normally the two contact
// frames coincide; if not, the chaser's point is rigidly offset from its frame).
struct ImpactResult {
  VecX v_chaser, v_payload;       // post-impact generalized velocities
  Vec3 impulse_force = Vec3::Zero();   // on the chaser at the contact point, orbital axes, N s
  Vec3 impulse_moment = Vec3::Zero();  // N m s (zero for the point and restitution models)
  double kinetic_before = 0.0, kinetic_after = 0.0;  // J, both systems
  int constraint_rows = 0;
  int jacobian_rank = 0;           // rank of [J, -J_p] restricted to the participating coordinates
  int chaser_rank = 0, payload_rank = 0;  // ranks of J and J_p (same rows and columns)
  // Of the constraint-space (Delassus) matrix; for the paper forms, of P (Eq. 9)
  // or K (Eq. 23).
  double condition_number = 0.0;
};

// Pose, velocity and Jacobian of a side's contact frame at its state.
FrameState contact_frame_state(const ImpactBody& side);

// Solves the impulsive constrained problem as one symmetric KKT system
//   [M  G^T] [ dv ]   [ 0 ]        M = diag(M_chaser, M_payload),
//   [G   0 ] [-imp] = [ r ],       G = [J, -J_p] (participating columns),
// r the required change of the relative contact velocity, by its Schur complement
// (the Delassus matrix G M^-1 G^T). Throws std::domain_error naming the ranks and
// condition number when the stacked contact Jacobian is rank deficient (e.g. a
// fixed-base arm at a singular configuration), std::invalid_argument for bad input.
ImpactResult solve_impact(const ImpactBody& chaser, const ImpactBody& payload, const ImpactOptions& options = {});

// The impact model by its name, as scenarios, runs and the C API give it:
// "flexible" (the arm's elastic coordinates take part: flexible_chaser) or
// "rigid" (they are held during the impact); std::invalid_argument otherwise.
bool flexible_impact_model(const std::string& impact_model);

// The paper's closed forms, for checking the KKT solve: Eqs. 14-17 (weld, needs
// P = J_p J_p^T and Q = J_p^T J_p invertible; throws std::domain_error otherwise)
// and Eqs. 21-25 (point contact with a single free rigid payload). Both are
// flexible impacts.
ImpactResult solve_impact_paper_eq16(const ImpactBody& chaser, const ImpactBody& payload);
ImpactResult solve_impact_paper_eq21(const ImpactBody& chaser, const ImpactBody& payload);

// After a plastic weld capture: the chaser with the payload attached (the payload's
// root becomes a fixed child of the chaser's contact body, mounted at the contact
// station at the relative pose at capture; its joints and beams are carried over,
// a payload body whose name the chaser already uses is renamed "payload.<name>";
// orbit from the chaser), and the combined state in which every material point has
// its position and post-impact velocity. Requires the payload's contact frame on
// its (free) root and post-impact contact frames moving together (a weld result);
// throws std::invalid_argument / std::domain_error otherwise.
struct CapturedSystem {
  Model model;
  VecX q, v;
  int first_payload_body = 0;      // index in model.bodies of the payload's root
};
CapturedSystem capture(const ImpactBody& chaser, const ImpactBody& payload, const ImpactResult& impact);
// Each beam keeps the shapes its own system resolved (Body::shapes and its tip
// body), so that the modal coordinates carry over.

// The combined model of a capture at the sides' poses, not finalized, every beam
// as given (a Fitted one is fitted afresh to the combined system): the payload's
// root first_payload_body, a fixed child of the chaser's contact frame.
Model welded_model(const ImpactBody& chaser, const ImpactBody& payload, int& first_payload_body);

}  // namespace postcapture
