#include "extra_sensor.hpp"

#include "mpos/training/point_sensor.hpp"

namespace mpos::cellsim {

sim::DistanceSensor extra_sensor(std::string_view spec) {
  const PointSensor p = parse_point_sensor(spec);
  sim::DistanceSensor s;
  s.name = p.name;
  s.origin = p.origin;
  s.direction = p.direction;
  s.noise_sigma = p.noise_sigma;
  s.min_distance = 20.0;
  s.max_distance = 150.0;
  return s;
}

}  // namespace mpos::cellsim
