#pragma once
// The camera score's landscape around the true poses of the simulated lab: per robot
// frame and variant, where l^2 over a grid of XY offsets (yaw true) and over yaw offsets (XY true)
// is least, and how far the voxel render's surfaces lie from the world mesh's.
#include <cstddef>
#include <optional>
#include <string>

#include "render/shading.hpp"
#include "render/triangle_scene.hpp"
#include "testing/camera_sim.hpp"

namespace texgrid::bench {

struct LandscapeOptions {
  std::size_t first_frame = 0;          ///< frames before this one are not scored
  double scanner_step_deg = 0.6;        ///< [deg] the map's scanner step, for the table's title
  bool mesh = false;                    ///< the two mesh variants too
  bool depth = false;                   ///< the voxel render's surface offsets from the mesh's too
  bool bands = false;                   ///< per frame, l^2 by 8-row band at the truth and at the best forward offset
  bool verbose = false;                 ///< per frame and variant, the minima
  std::optional<std::string> dump_dir;  ///< per-frame images (camera | mesh | render | inpainted)
};

/// Scores the run's frames with every variant (the model, point, mesh-point, mesh-area, masked and
/// the map's scene variants) and prints the table of where the minima lie.
void print_landscape(const test::CameraSimWorld& w, const render::TriangleScene& mesh, const render::Lighting& lighting,
                     const localize::CameraSensorModel& model, const LandscapeOptions& options);

}  // namespace texgrid::bench
