#pragma once
// A folder of RGB-D frames (the SUN3D / 3DMatch layout):
//   camera-intrinsics.txt        3x3 K matrix (fx 0 cx / 0 fy cy / 0 0 1)
//   frame-N.color.png | .jpg     8-bit RGB (optional per frame)
//   frame-N.depth.png            16-bit depth, raw units (e.g. millimetres), 0 = invalid
//   frame-N.pose.txt             optional 4x4 camera -> world matrix, row-major
// Listing and reading are split so that long sequences stream one frame at a time.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"
#include "formats/status.hpp"

namespace texgrid::formats {

struct CameraIntrinsics {
  double fx = 0.0, fy = 0.0;  ///< [px]
  double cx = 0.0, cy = 0.0;  ///< [px]
};

struct RgbdFrameFiles {
  std::string name;                     ///< "frame-000000"
  std::filesystem::path depth;
  std::optional<std::filesystem::path> color;
  std::optional<std::filesystem::path> pose;
};

struct RgbdFolder {
  std::filesystem::path dir;
  CameraIntrinsics intrinsics;
  std::vector<RgbdFrameFiles> frames;   ///< sorted by name
};

struct RgbdFrame {
  std::string name;
  int width = 0, height = 0;
  std::vector<std::uint16_t> depth;     ///< row-major, raw units, 0 = invalid
  std::vector<Rgb> color;               ///< row-major, width·height entries, or empty
  std::optional<Pose3> T_world_camera;  ///< camera (optical frame: x right, y down, z forward) -> world
};

/// Lists the frames of `dir` (every `stride`-th depth image by name) and reads the intrinsics.
/// Errors (kBadInput): missing folder, missing or malformed camera-intrinsics.txt, no depth frames.
Result<RgbdFolder> list_rgbd_folder(const std::filesystem::path& dir, int stride = 1);

/// Reads one frame. Errors name the file: unreadable image, depth not 16-bit single channel,
/// color size different from depth, pose not 16 finite numbers or not rigid.
Result<RgbdFrame> read_rgbd_frame(const RgbdFrameFiles& files);

/// Reads a whitespace-separated 3x3 K (camera-intrinsics.txt).
Result<CameraIntrinsics> read_intrinsics(const std::filesystem::path& path);
/// Reads a whitespace-separated 4x4 rigid transform (row-major, last row 0 0 0 1).
Result<Pose3> read_pose_matrix(const std::filesystem::path& path);

}  // namespace texgrid::formats
