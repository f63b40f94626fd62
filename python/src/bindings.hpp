// adrcsm Python module: the parts module.cpp assembles.
#pragma once

#include <pybind11/pybind11.h>

namespace adrcsm::python {

/// Everything, in the module adrcsm._core (module.cpp).
void init_module(pybind11::module_& m);

/// simulate(), to_toml() and sweep() (simulate.cpp).
void bind_simulator(pybind11::module_& m);

}  // namespace adrcsm::python
