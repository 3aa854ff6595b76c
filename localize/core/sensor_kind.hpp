#pragma once
// Which sensor model a localization run weighs its particles with, by name.
#include <optional>
#include <string>
#include <string_view>

namespace texgrid::localize {

enum class SensorKind { laser, camera, floorline };

/// "laser", "camera" or "floorline".
const char* sensor_kind_name(SensorKind kind);

/// The kind a name stands for; nullopt for any other name.
std::optional<SensorKind> parse_sensor_kind(std::string_view name);

/// Every kind's name in enum order, joined by `separator` (help texts and error messages).
std::string sensor_kind_names(std::string_view separator = ", ");

}  // namespace texgrid::localize
