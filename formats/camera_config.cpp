// camera.yaml: {width, height, hfov_deg | fx, fy, cx, cy, height_m, pitch_deg, x_m, y_m} (design.md conventions).
#include "formats/camera_config.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>

#include "formats/atomic_file.hpp"
#include "formats/yaml_fields.hpp"

namespace texgrid::formats {
namespace {

constexpr int kMaxImageSide = 100000;  // [px]

Status check_range(const std::string& where, const char* field, double value, double lo, double hi,
                   bool lo_open = false, bool hi_open = false) {
  const bool below = lo_open ? value <= lo : value < lo;
  const bool above = hi_open ? value >= hi : value > hi;
  if (below || above)
    return BadInput(fmt::format("{}: field '{}' = {} is out of range {}{}, {}{}", where, field, value, lo_open ? "(" : "[",
                                lo, hi, hi_open ? ")" : "]"));
  return {};
}

Status validate(const std::string& where, const CameraConfig& c) {
  if (auto st = check_range(where, "width", c.width, 1, kMaxImageSide); !st) return st;
  if (auto st = check_range(where, "height", c.height, 1, kMaxImageSide); !st) return st;
  if (auto st = check_range(where, "hfov_deg", c.hfov_deg, 0.0, 180.0, true, true); !st) return st;
  if (c.has_intrinsics()) {
    if (auto st = check_range(where, "fx", c.fx_px, 0.0, 1e7, true); !st) return st;
    if (auto st = check_range(where, "fy", c.fy_px, 0.0, 1e7, true); !st) return st;
    if (auto st = check_range(where, "cx", c.cx_px, -c.width, 2.0 * c.width); !st) return st;
    if (auto st = check_range(where, "cy", c.cy_px, -c.height, 2.0 * c.height); !st) return st;
  }
  if (auto st = check_range(where, "height_m", c.height_m, 0.0, 100.0); !st) return st;
  if (auto st = check_range(where, "pitch_deg", c.pitch_deg, -90.0, 90.0); !st) return st;
  if (auto st = check_range(where, "x_m", c.x_m, -100.0, 100.0); !st) return st;
  return check_range(where, "y_m", c.y_m, -100.0, 100.0);
}

}  // namespace

Result<CameraConfig> read_camera_config(const std::filesystem::path& path) {
  auto root = yaml::load_file(path);
  if (!root) return root.error();
  const std::string where = path.string();
  if (!root->IsMap()) return BadInput(fmt::format("{}: expected a mapping of camera fields", where));
  static const std::set<std::string> kKnown = {"width", "height", "hfov_deg", "fx", "fy", "cx", "cy",
                                               "height_m", "pitch_deg", "x_m", "y_m"};
  static const char* kIntrinsics[] = {"fx", "fy", "cx", "cy"};
  int intrinsics = 0;
  for (const auto& kv : *root) {
    const auto text = yaml::key_text(kv.first, where);
    if (!text) return text.error();
    const std::string& key = *text;
    if (!kKnown.count(key))
      return BadInput(fmt::format("{} ({}): unknown field '{}' (expected width, height, hfov_deg or fx, fy, cx, cy, "
                                  "height_m, pitch_deg, x_m, y_m)",
                                  where, yaml::line_of(kv.first), key));
    for (const char* k : kIntrinsics) intrinsics += key == k ? 1 : 0;
  }
  if (intrinsics != 0 && intrinsics != 4)
    return BadInput(fmt::format("{}: pinhole intrinsics need all of fx, fy, cx, cy ({} of 4 given)", where, intrinsics));
  if (intrinsics == 4 && (*root)["hfov_deg"])
    return BadInput(fmt::format("{} ({}): give either hfov_deg or fx, fy, cx, cy, not both", where,
                                yaml::line_of((*root)["hfov_deg"])));
  CameraConfig c;
  c.pitch_deg = c.x_m = c.y_m = 0.0;  // optional, default to a level camera over the base
  Status st = yaml::read_field(*root, "width", c.width, where);
  if (st) st = yaml::read_field(*root, "height", c.height, where);
  if (intrinsics == 4) {
    if (st) st = yaml::read_field(*root, "fx", c.fx_px, where);
    if (st) st = yaml::read_field(*root, "fy", c.fy_px, where);
    if (st) st = yaml::read_field(*root, "cx", c.cx_px, where);
    if (st) st = yaml::read_field(*root, "cy", c.cy_px, where);
    if (st && !(c.fx_px > 0.0)) st = BadInput(fmt::format("{}: field 'fx' = {} must be positive", where, c.fx_px));
    if (st && c.width > 0) c.hfov_deg = 2.0 * std::atan(0.5 * c.width / c.fx_px) * 180.0 / M_PI;
  } else if (st) {
    st = yaml::read_field(*root, "hfov_deg", c.hfov_deg, where);
  }
  if (st) st = yaml::read_field(*root, "height_m", c.height_m, where);
  if (st) st = yaml::read_field(*root, "pitch_deg", c.pitch_deg, where, /*optional=*/true);
  if (st) st = yaml::read_field(*root, "x_m", c.x_m, where, /*optional=*/true);
  if (st) st = yaml::read_field(*root, "y_m", c.y_m, where, /*optional=*/true);
  if (st) st = validate(where, c);
  if (!st) return st.error();
  return c;
}

Status write_camera_config(const std::filesystem::path& path, const CameraConfig& camera) {
  if (auto st = validate(path.string() + " (writing)", camera); !st) return st;
  return write_file_atomic(path, [&](std::ostream& out) {
    out << "# texgrid camera: pinhole, optical frame x right, y down, z forward; mounting relative to the robot base\n";
    out << fmt::format("width: {}\nheight: {}\n", camera.width, camera.height);
    if (camera.has_intrinsics())
      out << fmt::format("fx: {}\nfy: {}\ncx: {}\ncy: {}\n", camera.fx_px, camera.fy_px, camera.cx_px, camera.cy_px);
    else
      out << fmt::format("hfov_deg: {}\n", camera.hfov_deg);
    out << fmt::format("height_m: {}\npitch_deg: {}\nx_m: {}\ny_m: {}\n", camera.height_m, camera.pitch_deg, camera.x_m,
                       camera.y_m);
    return Status{};
  });
}

}  // namespace texgrid::formats
