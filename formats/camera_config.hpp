#pragma once
// `camera.yaml`: a pinhole camera mounted on the robot (design.md conventions).
// Optical frame: x right, y down, z forward.
#include <cmath>
#include <filesystem>

#include "formats/pose.hpp"
#include "formats/status.hpp"

namespace texgrid::formats {

struct CameraConfig {
  int width = 320;           ///< [px]
  int height = 240;          ///< [px]
  double hfov_deg = 48.0;    ///< horizontal field of view [deg] (the paper's webcam)
  double height_m = 0.19;    ///< optical centre above the floor [m]
  double pitch_deg = 0.0;    ///< downward tilt [deg], positive looks down
  double x_m = 0.0;          ///< mounting offset forward of the robot base [m]
  double y_m = 0.0;          ///< mounting offset to the left of the robot base [m]
  /// Pinhole intrinsics [px] of a calibrated camera, OpenCV's convention (pixel centres at integer
  /// coordinates, so a centred cx is (width - 1) / 2); fx_px 0: from hfov_deg, square, centred.
  double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0;

  bool has_intrinsics() const { return fx_px > 0.0; }
  double fx() const { return has_intrinsics() ? fx_px : 0.5 * width / std::tan(0.5 * hfov_deg * M_PI / 180.0); }
  double fy() const { return has_intrinsics() ? fy_px : fx(); }
  /// Principal point with pixel centres at +0.5 (pixel col's ray through (col + 0.5 - cx()) / fx()).
  double cx() const { return has_intrinsics() ? cx_px + 0.5 : 0.5 * width; }
  double cy() const { return has_intrinsics() ? cy_px + 0.5 : 0.5 * height; }

  /// Camera optical frame -> robot base frame (base at floor level, x forward, z up).
  Pose3 T_base_camera() const {
    Eigen::Matrix3d R_base_optical;  // optical z forward = base x, optical x right = -base y, y down = -z
    R_base_optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
    const double pitch = pitch_deg * M_PI / 180.0;
    Pose3 T = Pose3::Identity();
    T.linear() = Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()).toRotationMatrix() * R_base_optical;
    T.translation() = Eigen::Vector3d(x_m, y_m, height_m);
    return T;
  }
  /// Same config at another image size (scoring resolution): field of view kept (intrinsics
  /// scaled per axis, pixel centres kept).
  CameraConfig resized(int w, int h) const {
    CameraConfig c = *this;
    c.width = w;
    c.height = h;
    if (has_intrinsics()) {
      const double sx = double(w) / width, sy = double(h) / height;
      c.fx_px = fx_px * sx, c.fy_px = fy_px * sy;
      c.cx_px = (cx_px + 0.5) * sx - 0.5, c.cy_px = (cy_px + 0.5) * sy - 0.5;
    }
    return c;
  }
};

Result<CameraConfig> read_camera_config(const std::filesystem::path& path);
Status write_camera_config(const std::filesystem::path& path, const CameraConfig& camera);

}  // namespace texgrid::formats
