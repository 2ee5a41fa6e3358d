#pragma once
// Scenario files (TOML) for the simulator. Every key has the default of the simulation's structs and
// is checked: a wrong type, an unknown key or a value out of range stops the load with
// "FILE:LINE: section.key: what was expected".
#include <string>

#include "monorail/navigation/result.hpp"
#include "monorail/simulation/simulation.hpp"

namespace monorail::adapters {

navigation::Result<simulation::SimulationScenario> loadScenario(const std::string& path);

}  // namespace monorail::adapters
