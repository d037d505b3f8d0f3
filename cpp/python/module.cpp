// The extension module postcapture._core: one bind_<topic> per file in this folder.
#include <pybind11/pybind11.h>

namespace py = pybind11;

void bind_model(py::module_& m);
void bind_dynamics(py::module_& m);
void bind_integrate(py::module_& m);
void bind_impact(py::module_& m);
void bind_control(py::module_& m);
void bind_scenario(py::module_& m);
void bind_urdf(py::module_& m);

PYBIND11_MODULE(_core, m) {
  m.doc() = "postcapture C++ core: flexible multibody dynamics of spacecraft-manipulator-payload systems";
  m.attr("__version__") = POSTCAPTURE_VERSION;
  bind_model(m);
  bind_dynamics(m);
  bind_integrate(m);
  bind_impact(m);
  bind_control(m);
  bind_scenario(m);
  bind_urdf(m);
}
