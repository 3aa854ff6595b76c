#pragma once
// The one place a run's sensor model is made: from its kind and that model's configuration.
#include <filesystem>
#include <memory>
#include <string>

#include "formats/grid2d.hpp"
#include "formats/status.hpp"
#include "localize/camera/camera_sensor_model.hpp"
#include "localize/core/sensor_kind.hpp"
#include "localize/core/sensor_model.hpp"
#include "localize/floorline/floorline_sensor_model.hpp"
#include "localize/laser/laser_beams.hpp"
#include "localize/laser/laser_model_kind.hpp"

namespace texgrid::localize {

/// Every sensor model's parameters; `kind` chooses the one a run uses.
struct SensorConfig {
  SensorKind kind = SensorKind::laser;
  LaserModelKind laser_model = LaserModelKind::likelihood;
  LaserModelConfig laser;
  CameraModelConfig camera;
  FloorlineModelConfig floorline;
};

/// A made sensor model; `camera` is the same model when it is the camera's (its debug comparisons
/// read the camera model itself), else null.
struct SensorModelMade {
  std::unique_ptr<SensorModel> model;
  const CameraSensorModel* camera = nullptr;
};

/// The laser models and the floor boundary weigh against `floor_map`; the camera renders the
/// textured grid of `map_dir`.
Result<SensorModelMade> make_sensor_model(const SensorConfig& config, const formats::Grid2D& floor_map,
                                          const std::filesystem::path& map_dir);

}  // namespace texgrid::localize
