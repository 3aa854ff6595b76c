#include "pipeline/register/rgbd_ingest.hpp"

#include <fmt/format.h>

namespace texgrid::pipeline {

Result<IngestedFrame> rgbd_to_cloud(const formats::RgbdFrame& frame, const formats::CameraIntrinsics& K,
                                    const RgbdIngestConfig& config) {
  if (!(config.depth_scale > 0.0) || !(config.min_depth_m >= 0.0) || !(config.max_depth_m > config.min_depth_m))
    return BadInput(fmt::format("frame {}: need depth scale > 0 and 0 <= min depth < max depth (got {}, {}, {})",
                                frame.name, config.depth_scale, config.min_depth_m, config.max_depth_m));
  if (!(K.fx > 0.0) || !(K.fy > 0.0)) return BadInput(fmt::format("frame {}: focal lengths must be positive", frame.name));
  const auto pixels = static_cast<std::size_t>(frame.width) * static_cast<std::size_t>(frame.height);
  if (frame.depth.size() != pixels || (!frame.color.empty() && frame.color.size() != pixels))
    return BadInput(fmt::format("frame {}: {}x{} image but {} depth and {} color values", frame.name, frame.width,
                                frame.height, frame.depth.size(), frame.color.size()));
  IngestedFrame out;
  out.pose_known = frame.T_world_camera.has_value();
  if (out.pose_known) out.T_world_camera = *frame.T_world_camera;
  if (!frame.color.empty()) out.cloud.colors.reserve(pixels);
  out.cloud.points.reserve(pixels);
  for (int v = 0; v < frame.height; ++v)
    for (int u = 0; u < frame.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(frame.width) + static_cast<std::size_t>(u);
      if (frame.depth[i] == 0) {
        ++out.invalid_pixels;
        continue;
      }
      const double z = frame.depth[i] * config.depth_scale;
      if (z < config.min_depth_m || z > config.max_depth_m) {
        ++out.out_of_range;
        continue;
      }
      out.cloud.points.emplace_back(static_cast<float>((u - K.cx) * z / K.fx), static_cast<float>((v - K.cy) * z / K.fy),
                                    static_cast<float>(z));
      if (!frame.color.empty()) out.cloud.colors.push_back(frame.color[i]);
    }
  if (out.cloud.empty())
    return BadInput(fmt::format("frame {}: no valid depth ({} pixels invalid, {} outside [{}, {}] m)", frame.name,
                                out.invalid_pixels, out.out_of_range, config.min_depth_m, config.max_depth_m));
  return out;
}

}  // namespace texgrid::pipeline
