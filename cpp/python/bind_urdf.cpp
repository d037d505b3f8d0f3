// URDF import (io/urdf.hpp).
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "postcapture/io/urdf.hpp"

namespace py = pybind11;
using namespace postcapture;

void bind_urdf(py::module_& m) {
  py::class_<UrdfRobot>(m, "UrdfRobot", "A URDF robot read into a Model, and what of the file the model does not carry.")
      .def_readonly("model", &UrdfRobot::model, "The finalized Model: one rigid body per link with mass.")
      .def_readonly("warnings", &UrdfRobot::warnings,
                    "Per joint with limits, damping or friction: that they are read but not yet modelled.");
  m.def(
      "load_urdf",
      [](const std::string& path, const std::string& base, bool floating) {
        return load_urdf(path, UrdfOptions{base, floating});
      },
      py::arg("path"), py::arg("base") = "", py::arg("floating") = true,
      "Reads a URDF file with urdfdom: links become rigid bodies with their inertials, revolute, continuous and "
      "fixed joints keep their origins and axes; base (default: the root link) on a free joint if floating, else "
      "fixed. ValueError naming the file, the element and the parser's message.");
  m.def(
      "parse_urdf",
      [](const std::string& xml, const std::string& source, const std::string& base, bool floating) {
        return parse_urdf(xml, source, UrdfOptions{base, floating});
      },
      py::arg("xml"), py::arg("source") = "<string>", py::arg("base") = "", py::arg("floating") = true,
      "load_urdf of a URDF text; source names it in messages.");
}
