// camera.yaml: {width, height, hfov_deg, height_m, pitch_deg, x_m, y_m} (design.md conventions).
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
  static const std::set<std::string> kKnown = {"width", "height", "hfov_deg", "height_m", "pitch_deg", "x_m", "y_m"};
  for (const auto& kv : *root) {
    const auto text = yaml::key_text(kv.first, where);
    if (!text) return text.error();
    const std::string& key = *text;
    if (!kKnown.count(key))
      return BadInput(fmt::format("{} ({}): unknown field '{}' (expected width, height, hfov_deg, height_m, pitch_deg, x_m, y_m)",
                                  where, yaml::line_of(kv.first), key));
  }
  CameraConfig c;
  c.pitch_deg = c.x_m = c.y_m = 0.0;  // optional, default to a level camera over the base
  Status st = yaml::read_field(*root, "width", c.width, where);
  if (st) st = yaml::read_field(*root, "height", c.height, where);
  if (st) st = yaml::read_field(*root, "hfov_deg", c.hfov_deg, where);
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
    out << fmt::format("width: {}\nheight: {}\nhfov_deg: {}\nheight_m: {}\npitch_deg: {}\nx_m: {}\ny_m: {}\n", camera.width,
                       camera.height, camera.hfov_deg, camera.height_m, camera.pitch_deg, camera.x_m, camera.y_m);
    return Status{};
  });
}

}  // namespace texgrid::formats
