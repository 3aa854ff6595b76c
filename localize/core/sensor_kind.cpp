#include "localize/core/sensor_kind.hpp"

#include <array>

namespace texgrid::localize {
namespace {

constexpr std::array<SensorKind, 3> kKinds = {SensorKind::laser, SensorKind::camera, SensorKind::floorline};

}  // namespace

const char* sensor_kind_name(SensorKind kind) {
  switch (kind) {
    case SensorKind::laser: return "laser";
    case SensorKind::camera: return "camera";
    case SensorKind::floorline: return "floorline";
  }
  return "laser";
}

std::optional<SensorKind> parse_sensor_kind(std::string_view name) {
  for (const SensorKind kind : kKinds)
    if (name == sensor_kind_name(kind)) return kind;
  return std::nullopt;
}

std::string sensor_kind_names(std::string_view separator) {
  std::string names;
  for (const SensorKind kind : kKinds) {
    if (!names.empty()) names += separator;
    names += sensor_kind_name(kind);
  }
  return names;
}

}  // namespace texgrid::localize
