#pragma once
// mpos-cellsim --extra-sensor: a distance sensor of given geometry added to the cell, written as
// `mpos advise --sensor` takes it (NAME:X,Y,Z:DX,DY,DZ[:SIGMA], tool frame, mm), so a suggested
// sensor can be tried on the simulated cell as proposed.

#include <string_view>

#include "mpos/sim/cell_geometry.hpp"

namespace mpos::cellsim {

// The sensor of `spec` with the Fig. 4 sensors' measuring range (20..150 mm) and resolution.
// Throws std::invalid_argument naming what is wrong (training/point_sensor.hpp).
sim::DistanceSensor extra_sensor(std::string_view spec);

}  // namespace mpos::cellsim
