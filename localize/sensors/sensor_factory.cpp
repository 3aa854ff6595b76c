#include "localize/sensors/sensor_factory.hpp"

#include <fmt/format.h>

#include "localize/laser/laser_models.hpp"

namespace texgrid::localize {

Result<SensorModelMade> make_sensor_model(const SensorConfig& config, const formats::Grid2D& floor_map,
                                          const std::filesystem::path& map_dir) {
  SensorModelMade made;
  switch (config.kind) {
    case SensorKind::floorline:
      made.model = std::make_unique<FloorlineSensorModel>(floor_map, config.floorline);
      return made;
    case SensorKind::camera: {  // the 3D textured grid of map_dir, rendered
      auto scene = load_voxel_scene(map_dir);
      if (!scene) return scene.error();
      auto camera = std::make_unique<CameraSensorModel>(std::move(scene).value(), config.camera);
      made.camera = camera.get();
      made.model = std::move(camera);
      return made;
    }
    case SensorKind::laser:
      break;
  }
  switch (config.laser_model) {
    case LaserModelKind::likelihood: made.model = std::make_unique<LikelihoodFieldModel>(floor_map, config.laser); break;
    case LaserModelKind::beam: made.model = std::make_unique<BeamModel>(floor_map, config.laser); break;
    case LaserModelKind::propagation: made.model = std::make_unique<PropagationModel>(floor_map, config.laser); break;
  }
  return made;
}

}  // namespace texgrid::localize
