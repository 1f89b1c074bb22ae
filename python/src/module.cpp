// The extension module hexplorer._hexplorer: one bind_* per area (bindings.hpp); the parts
// this build has are listed in `parts`.
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include "bindings.hpp"

NB_MODULE(_hexplorer, m) {
  namespace py = hexplorer::python;
  m.doc() = "Hexplorer hexapod controller library: kinematics (thesis ch. 4), the wave gait (ch. 3), "
            "simulation, calibration and campaigns. SI units (m, rad, s) throughout.";
  py::nb::exception<py::Error>(m, "Error", PyExc_ValueError);
  std::vector<std::string> parts{"kinematics", "gait", "hal", "control", "description", "plant"};
#ifdef HEXPLORER_PY_SIM
  parts.emplace_back("sim");
#endif
#ifdef HEXPLORER_PY_BULLET
  parts.emplace_back("bullet");
#endif
#ifdef HEXPLORER_PY_RENDER
  parts.emplace_back("render");
#endif
#ifdef HEXPLORER_PY_CALIB
  parts.emplace_back("calib");
#endif
#ifdef HEXPLORER_PY_CAMPAIGN
  parts.emplace_back("campaign");
#endif
  m.attr("parts") = parts;
  py::bind_model(m);
  py::bind_kinematics(m);
  py::bind_gait(m);
#ifdef HEXPLORER_PY_SIM
  py::bind_sim(m);
#endif
#ifdef HEXPLORER_PY_CALIB
  py::bind_calib(m);
#endif
#ifdef HEXPLORER_PY_CAMPAIGN
  py::bind_campaign(m);
#endif
}
