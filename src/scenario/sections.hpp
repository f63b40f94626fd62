// adrcsm scenario files: the readers of a scenario's sections that live in files of their own,
// internal to src/scenario: the plant and the layer around it (plant_reader.cpp), the
// controllers (controller_reader.cpp); scenario.cpp reads the rest and calls them in order.
#pragma once

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <memory>
#include <string>

#include "reader.hpp"
#include "scenario.hpp"
#include "sim/plant.hpp"

namespace adrcsm::scenario::detail {

/// A name used in file names: starts with a letter or digit; then letters, digits, '_',
/// '-' and, unless it names a controller (whose name is a segment of --set keys), '.'.
inline bool valid_name(const std::string& s, bool allow_dot = true) {
  return !s.empty() && std::isalnum(static_cast<unsigned char>(s[0])) &&
         std::all_of(s.begin(), s.end(), [&](char c) {
           return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' ||
                  (allow_dot && c == '.');
         });
}

/// A { type = KEY, ... } law table.
sim::LawConfig read_law(Reader& r);

/// [plant], then the sensor, actuator and disturbance layer around it; the plant (none where
/// [plant] had an error; without the layer where the layer had one).
std::unique_ptr<sim::Plant> read_plant_and_layer(Reader& r, const toml::table& root, Scenario& sc);

/// The RK4 step sample_time / substeps against the plant's largest stable step (a stiff
/// plant: the joint pair's smoothed friction, or the actuator's lag integrated with it).
void check_plant_step(Reader& r, const toml::table& root, const Scenario& sc,
                      const sim::Plant& plant, const std::string& path);

/// The [[controller]] tables: names unique, and the model observer only on a plant that
/// knows e3 (none where the plant could not be read).
void read_controllers(Reader& r, Scenario& sc, const sim::Plant* plant, const std::string& path,
                      Diagnostics& diag);

}  // namespace adrcsm::scenario::detail
