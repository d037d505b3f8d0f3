// The names of the integrator choices, as scenario files, both command lines,
// Python and the results spell them.
#pragma once

#include <string>
#include <vector>

#include "postcapture/solver/integrate.hpp"

namespace postcapture {

// Chooses an integrator by its command-line name: cvode-adams, cvode-bdf, rk4.
Integrator parse_integrator(const std::string& name);
std::string integrator_name(Integrator integrator);
std::vector<std::string> integrator_names();  // every name parse_integrator accepts

// Chooses CVODE's Newton Jacobian (NewtonJacobian) by its scenario-file name:
// elastic, difference-quotient, structured.
NewtonJacobian parse_newton_jacobian(const std::string& name);
std::string newton_jacobian_name(NewtonJacobian jacobian);
std::vector<std::string> newton_jacobian_names();  // every name parse_newton_jacobian accepts

}  // namespace postcapture
