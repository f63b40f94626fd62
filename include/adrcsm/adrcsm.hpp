// adrcsm: umbrella header of the controller core (standard library only).
#pragma once

#include "controller.hpp"
#include "observers.hpp"
#include "params.hpp"
#include "reaching_laws.hpp"
#include "surface.hpp"
