// Internal loads at the root section of a body, recovered by force summation:
// the wrench that the parent side exerts on the body and everything outboard of
// it, from the D'Alembert forces (inertial, gravity and gravity gradient, the
// rotating orbital frame's) of all their mass elements at the solved
// accelerations. It converges as fast as the accelerations do, unlike the modal
// EI w''(0) (outputs.hpp), and about a joint's axis it is the joint's torque.
// Pinocchio's convention for the force a joint transmits (data.f: from the parent
// to the child).
#pragma once

#include <array>
#include <vector>

#include "postcapture/multibody/data.hpp"
#include "postcapture/multibody/model.hpp"

namespace postcapture {

// In the body's root frame axes (x along a beam; the undeformed axes), about the
// root frame origin: force.x is axial (negative in tension: the parent pulls the
// body inward), force.y, .z the shears; moment.x the torsion, moment.y, .z the
// bending moments about y and z (moment.z bends a beam toward y).
struct SectionLoad {
  Vec3 force = Vec3::Zero();   // N
  Vec3 moment = Vec3::Zero();  // N m
};

// The root section loads of every body at (q, v) with accelerations v_dot (those
// of M v_dot = c + f, e.g. forward_dynamics with the applied forces f). The loads
// that f applies are taken to be joint torques and forces on the base (what the
// controllers apply): a joint's torque is part of its section's load, and a
// modal entry of f, a load spread over a beam, would be missed. A body
// welded to a rigid parent has its mass lumped into the parent's (model.hpp): its
// entry is NaN. Runs forward kinematics itself, and leaves each body's local
// accelerations u_dot in data.articulated[i].acceleration, as the recursion does.
std::vector<SectionLoad> root_section_loads(const Model& model, Data& data, const VecX& q, const VecX& v,
                                            const VecX& v_dot);

// The same from what articulated_forward_dynamics (dynamics.hpp) leaves in `data`
// at the state and forces it was given: the wrench across a body's root is its
// articulated inertia times its accelerations plus its articulated bias,
// I^A u_dot + p^A (Featherstone), so the bodies are not summed again.
std::vector<SectionLoad> root_section_loads(const Model& model, const Data& articulated);

// A section load as six resultants in the signs of the modal outputs
// (outputs.hpp's root_moment): axial force (positive in tension), shear along y
// and along z (of the inboard part on the outboard), N; torsion, bending moment
// toward y and toward z, signed as GJ phi' and EI w'', N m.
std::array<double, 6> section_resultants(const SectionLoad& load);

// The stations of a beam at which its section loads are recovered, with the mode
// values the recovery needs there and at the Gauss points between them (as many
// per stretch as the beam has): made once, since mode values cost more than loads.
struct SectionStations {
  // Points of the beam, a row each, so that a stretch's sums are short loops:
  // their places along the beam, masses (Gauss points), mode values and
  // foreshortening slope products (StationModes' hy, hz, entry i * modes + j;
  // none without geometric stiffening); and the slices' polar inertia, summed
  // and times each torsion mode.
  struct Points {
    double mass_sum = 0.0, polar = 0.0;  // kg, kg m^2
    VecX x, mass;                        // m, kg
    MatX wy, wz, hy, hz;
    VecX polar_twist;                    // kg m^2 per unit amplitude
  };
  int body = -1;
  std::vector<double> station;  // m from the root, ascending, within [0, length]
  Points centre;                // the stations' centres (no masses)
  std::vector<Points> stretch;  // per station: the Gauss points of the stretch before it (none before the root)
};
SectionStations section_stations(const Model& model, int body, const std::vector<double>& stations);

// `interior` stations evenly between the root and the tip, and both ends.
std::vector<double> even_stations(double length, int interior);

// The section loads of a beam at its stations: the wrench the inboard part exerts
// on all outboard of the section, about the section's (deflected) centre, in the
// body's root frame axes as above. From the root's load less the D'Alembert
// forces of the stretch between the root and the station and the root loads of
// the bodies mounted there. A body mounted at a station is outboard of it: the
// tip station carries the tip mass and the tip's bodies. The slices' rotary
// inertia is taken as the dynamics takes it.
std::vector<SectionLoad> beam_section_loads(const Model& model, Data& data, const VecX& q, const VecX& v,
                                            const VecX& v_dot, const SectionStations& stations);
// The same from the root loads at (q, v, v_dot) (either root_section_loads, which
// leave data's kinematics and accelerations at that state), for several beams at
// one state.
std::vector<SectionLoad> beam_section_loads(const Model& model, const Data& data, const VecX& q, const VecX& v,
                                            const VecX& v_dot, const std::vector<SectionLoad>& roots,
                                            const SectionStations& stations);

}  // namespace postcapture
