// The fitted bending shapes: each beam's Pinned or Clamped eigenfunctions,
// carrying what the model holds at its tip.
#pragma once

#include "postcapture/multibody/model.hpp"

namespace postcapture {

// Fills every beam's Body::shapes and its shape tip body. A Fitted beam is
// Pinned on a revolute joint (no moment at its root) and Clamped on a fixed one;
// unless shape_tip_mass (shape_tip_inertia) is given, it carries its own tip body
// plus what is mounted at its tip: a welded body with its mass and its rotary
// inertia about the tip point, and everything beyond a joint, or beyond that
// welded body, as its mass at the tip (a free joint passes no moment; what is
// outboard of it moves the tip by its mass, at most). Bodies along the span are
// left to the shapes. The shapes only span the deflections; the dynamics take
// every body as it is, so this choice sets how fast they converge, never what
// they converge to. A tip body is capped at kMaxTipBodyRatio times the beam's,
// where the shapes have long stopped changing.
void resolve_bending_shapes(Model& model);

}  // namespace postcapture
