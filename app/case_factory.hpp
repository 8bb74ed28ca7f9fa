#pragma once
// From a validated [case] type to the Simulation that runs it.
#include <memory>

#include "config/config.hpp"
#include "driver/simulation.hpp"

namespace sandflow::app {

/// Reads [case] and the sections of the chosen case; nothing heavy happens here.
std::unique_ptr<Simulation> make_simulation(Config& cfg);

}  // namespace sandflow::app
