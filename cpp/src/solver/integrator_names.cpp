#include "postcapture/solver/integrator_names.hpp"

#include <stdexcept>
#include <utility>

namespace postcapture {

namespace {
const std::pair<Integrator, const char*> kIntegrators[] = {
    {Integrator::CvodeAdams, "cvode-adams"}, {Integrator::CvodeBdf, "cvode-bdf"}, {Integrator::RK4, "rk4"}};
const std::pair<NewtonJacobian, const char*> kJacobians[] = {{NewtonJacobian::Elastic, "elastic"},
                                                             {NewtonJacobian::DifferenceQuotient, "difference-quotient"},
                                                             {NewtonJacobian::Structured, "structured"}};

template <class E, std::size_t N>
std::vector<std::string> names(const std::pair<E, const char*> (&table)[N]) {
  std::vector<std::string> out;
  for (const auto& [value, name] : table) out.emplace_back(name);
  return out;
}

// The value named `name` in table; else an error naming `key` and the names.
template <class E, std::size_t N>
E by_name(const std::pair<E, const char*> (&table)[N], const std::string& key, const std::string& name) {
  std::string expected;
  for (const auto& [value, known] : table) {
    if (name == known) return value;
    expected += std::string(expected.empty() ? "" : " ") + "\"" + known + "\"";
  }
  throw std::invalid_argument(key + " = \"" + name + "\": expected one of " + expected);
}

template <class E, std::size_t N>
std::string name_of(const std::pair<E, const char*> (&table)[N], E value) {
  for (const auto& [known, name] : table)
    if (known == value) return name;
  return "?";
}
}  // namespace

std::vector<std::string> integrator_names() { return names(kIntegrators); }
Integrator parse_integrator(const std::string& name) { return by_name(kIntegrators, "integrator", name); }
std::string integrator_name(Integrator integrator) { return name_of(kIntegrators, integrator); }

std::vector<std::string> newton_jacobian_names() { return names(kJacobians); }
NewtonJacobian parse_newton_jacobian(const std::string& name) { return by_name(kJacobians, "newton_jacobian", name); }
std::string newton_jacobian_name(NewtonJacobian jacobian) { return name_of(kJacobians, jacobian); }

}  // namespace postcapture
