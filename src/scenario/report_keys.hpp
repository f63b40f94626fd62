// adrcsm scenario files: the tables that feed the reports, not the simulation: [paper]
// (the paper's values beside ours), [band_study] (sample times to rerun every controller
// at) and [[target]] (ratios the reproduction report checks).
#pragma once

#include "reader.hpp"
#include "scenario.hpp"

namespace adrcsm::scenario {

void read_paper(Reader& r, Scenario& sc);
void read_band_study(Reader& r, Scenario& sc);
void read_noise_study(Reader& r, Scenario& sc);
/// After the controllers: a target names two of them.
void read_targets(Reader& r, Scenario& sc);

}  // namespace adrcsm::scenario
