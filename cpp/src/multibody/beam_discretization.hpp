// A beam's discretization: its shape functions at Gauss points enough to
// integrate its mode products exactly, and from them its mass, stiffness,
// damping and foreshortening integrals.
#pragma once

#include "postcapture/multibody/model.hpp"

namespace postcapture {

// Fills `d` for the beam of `body` (its BeamProperties checked by the builder).
void discretize(const Body& body, BeamDiscretization& d);

}  // namespace postcapture
