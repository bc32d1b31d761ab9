#include "mpos/training/point_sensor.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "mpos/training/number_text.hpp"
#include "mpos/training/trace.hpp"

namespace mpos {

Eigen::Vector3d dof_axis(Dof d) {
  switch (d) {
    case Dof::X:
    case Dof::C:
      return Eigen::Vector3d::UnitX();
    case Dof::Y:
    case Dof::B:
      return Eigen::Vector3d::UnitY();
    case Dof::Z:
    case Dof::A:
      return Eigen::Vector3d::UnitZ();
  }
  return Eigen::Vector3d::Zero();
}

Eigen::VectorXd point_sensor_sensitivity(const PointSensor& sensor, const std::vector<Dof>& dofs) {
  const Eigen::Vector3d d = sensor.direction.normalized();
  const Eigen::Vector3d translation_row = -d;
  const Eigen::Vector3d rotation_row = -sensor.origin.cross(d) * (std::numbers::pi / 180.0);
  Eigen::VectorXd g(static_cast<Eigen::Index>(dofs.size()));
  for (std::size_t j = 0; j < dofs.size(); ++j) {
    const Eigen::Vector3d& row = is_rotational(dofs[j]) ? rotation_row : translation_row;
    g[static_cast<Eigen::Index>(j)] = row.dot(dof_axis(dofs[j]));
  }
  return g;
}

namespace {

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= text.size(); ++i) {
    if (i == text.size() || text[i] == separator) {
      parts.push_back(text.substr(start, i - start));
      start = i + 1;
    }
  }
  return parts;
}

[[noreturn]] void bad_spec(std::string_view spec, const std::string& what) {
  throw std::invalid_argument("sensor '" + std::string(spec) + "': " + what +
                              " (expected NAME:X,Y,Z:DX,DY,DZ[:SIGMA], tool frame, mm)");
}

Eigen::Vector3d three_numbers(std::string_view spec, std::string_view part, const char* what) {
  const std::vector<std::string_view> fields = split(part, ',');
  if (fields.size() != 3) {
    bad_spec(spec, std::string(what) + " '" + std::string(part) + "' is not three numbers");
  }
  Eigen::Vector3d v;
  for (Eigen::Index i = 0; i < 3; ++i) {
    const std::optional<double> x = parse_number(fields[static_cast<std::size_t>(i)]);
    if (!x || !std::isfinite(*x)) {
      bad_spec(spec, std::string(what) + " '" + std::string(part) + "' is not three numbers");
    }
    v[i] = *x;
  }
  return v;
}

}  // namespace

PointSensor parse_point_sensor(std::string_view spec) {
  const std::vector<std::string_view> parts = split(spec, ':');
  if (parts.size() != 3 && parts.size() != 4) {
    bad_spec(spec, "it has " + std::to_string(parts.size()) + " ':'-separated parts");
  }
  PointSensor s;
  s.name = std::string(parts[0]);
  if (!is_valid_signal_name(s.name)) {
    bad_spec(spec, "the name '" + s.name + "' is not made of [A-Za-z0-9_.-]+");
  }
  s.origin = three_numbers(spec, parts[1], "the origin");
  const Eigen::Vector3d beam = three_numbers(spec, parts[2], "the beam direction");
  if (!(beam.norm() > 1e-9)) {
    bad_spec(spec, "the beam direction is zero");
  }
  s.direction = beam.normalized();
  if (parts.size() == 4) {
    const std::optional<double> sigma = parse_number(parts[3]);
    if (!sigma || !std::isfinite(*sigma) || *sigma < 0.0) {
      bad_spec(spec, "the noise sigma '" + std::string(parts[3]) + "' is not a number >= 0");
    }
    s.noise_sigma = *sigma;
  }
  return s;
}

std::string format_point_sensor(const PointSensor& sensor) {
  const auto three = [](const Eigen::Vector3d& v) {
    // + 0.0: no "-0" in the spec.
    return format_number(v.x() + 0.0) + "," + format_number(v.y() + 0.0) + "," +
           format_number(v.z() + 0.0);
  };
  return sensor.name + ":" + three(sensor.origin) + ":" + three(sensor.direction) + ":" +
         format_number(sensor.noise_sigma);
}

}  // namespace mpos
