// adrcsm: umbrella header of the controller core (standard library only).
#pragma once

#include "band.hpp"
#include "controller.hpp"
#include "controller_n.hpp"
#include "observers.hpp"
#include "observers/leso_n.hpp"
#include "params.hpp"
#include "reaching_laws.hpp"
#include "reaching_time.hpp"
#include "sampled.hpp"
#include "surface.hpp"
