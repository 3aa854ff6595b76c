// FloorMaps -> files in MAPDIR. map_server files through formats::write_map_server; the two PNGs
// through OpenCV (imgproc for the scale bar, imgcodecs to encode), each written atomically.
#include "pipeline/floor/floor_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

#include "formats/atomic_file.hpp"
#include "pipeline/floor/floor_views.hpp"
#include "pipeline/floor/top_view_fill.hpp"

namespace texgrid::pipeline {
namespace fs = std::filesystem;
namespace {

const cv::Vec3b kUnknownBgr(235, 206, 170);    // no voxel in the column: light blue, as never seen in floor_prob_view.png
const cv::Vec3b kUncoloredBgr(200, 200, 200);  // a voxel without colored points

Status write_png(const fs::path& path, const cv::Mat& image) {
  return formats::write_path_atomic(path, [&](const fs::path& temp) -> Status {
    if (!cv::imwrite(temp.string(), image)) return BadInput(fmt::format("{}: cannot encode or write the PNG", path.string()));
    return {};
  });
}

/// The largest 1, 2 or 5 x 10^k metres not longer than `max_m`.
double nice_length(double max_m) {
  const double decade = std::pow(10.0, std::floor(std::log10(max_m)));
  for (const double step : {5.0, 2.0, 1.0}) {
    if (step * decade <= max_m) return step * decade;
  }
  return decade;
}

/// Draws a scale bar of a round length in a white strip below the map (height `strip` px).
void draw_scale_bar(cv::Mat& canvas, int map_rows, double metres_per_px) {
  const double length_m = nice_length(0.3 * canvas.cols * metres_per_px);
  const int bar_px = std::max(1, static_cast<int>(std::lround(length_m / metres_per_px)));
  const int y = map_rows + 12;
  cv::rectangle(canvas, cv::Point(10, y), cv::Point(10 + bar_px, y + 6), cv::Scalar(0, 0, 0), cv::FILLED);
  const std::string label = length_m >= 1.0 ? fmt::format("{:g} m", length_m) : fmt::format("{:g} cm", length_m * 100.0);
  cv::putText(canvas, label, cv::Point(18 + bar_px, y + 8), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
}

cv::Mat render_color_view(const formats::Grid2D& frame, const TopView& top) {
  const HeightEncoding range = height_encoding(top);
  const double span = range.max_z - range.min_z;
  const int scale = std::clamp(static_cast<int>(std::ceil(640.0 / std::max(frame.width, frame.height))), 1, 8);
  constexpr int kStrip = 30;
  const int cols = std::max(frame.width * scale, 200);
  cv::Mat canvas(frame.height * scale + kStrip, cols, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int iy = 0; iy < frame.height; ++iy) {
    for (int ix = 0; ix < frame.width; ++ix) {
      const std::size_t c = static_cast<std::size_t>(iy) * frame.width + ix;
      cv::Vec3b bgr = kUnknownBgr;
      if (!std::isnan(top.top_z[c])) {
        const double t = span > 0 ? (top.top_z[c] - range.min_z) / span : 1.0;
        const double shade = 0.55 + 0.45 * t;  // lower surfaces darker
        const cv::Vec3b base = top.has_color[c] ? cv::Vec3b(top.color[c].b, top.color[c].g, top.color[c].r) : kUncoloredBgr;
        for (int k = 0; k < 3; ++k) bgr[k] = static_cast<std::uint8_t>(std::lround(base[k] * shade));
      }
      const int row = (frame.height - 1 - iy) * scale;  // image row 0 = max y
      canvas(cv::Rect(ix * scale, row, scale, scale)).setTo(cv::Scalar(bgr[0], bgr[1], bgr[2]));
    }
  }
  draw_scale_bar(canvas, frame.height * scale, frame.resolution / scale);
  return canvas;
}

cv::Mat render_height(const formats::Grid2D& frame, const TopView& top, const HeightEncoding& enc) {
  cv::Mat image(frame.height, frame.width, CV_16UC1, cv::Scalar(0));
  for (int iy = 0; iy < frame.height; ++iy) {
    for (int ix = 0; ix < frame.width; ++ix) {
      const float z = top.top_z[static_cast<std::size_t>(iy) * frame.width + ix];
      if (std::isnan(z)) continue;
      const double units = std::clamp(std::round((z - enc.offset) / enc.scale), 0.0, 65534.0);
      image.at<std::uint16_t>(frame.height - 1 - iy, ix) = static_cast<std::uint16_t>(units + 1);
    }
  }
  return image;
}

Status write_height_yaml(const fs::path& path, const formats::Grid2D& frame, const HeightEncoding& enc, double floor_z) {
  return formats::write_file_atomic(path, [&](std::ostream& out) {
    out << "# Height of the topmost occupied voxel (its top face) per cell, world z in metres.\n"
        << "# value 0 = no voxel; otherwise z = offset + (value - 1) * scale. Image row 0 = largest y.\n"
        << fmt::format("image: floor_height.png\nencoding: uint16\nresolution: {}\norigin: [{}, {}, 0.0]\n",
                       frame.resolution, frame.origin.x(), frame.origin.y())
        << fmt::format("min_z: {}\nmax_z: {}\noffset: {}\nscale: {}\nunknown_value: 0\nfloor_z: {}\n", enc.min_z,
                       enc.max_z, enc.offset, enc.scale, floor_z);
    return Status{};
  });
}

/// A number as YAML writes it: .inf and -.inf for the unbounded ends.
std::string yaml_number(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  return fmt::format("{:.4f}", v);
}

}  // namespace

HeightEncoding height_encoding(const TopView& top) {
  HeightEncoding enc;
  bool any = false;
  for (const float z : top.top_z) {
    if (std::isnan(z)) continue;
    enc.min_z = any ? std::min(enc.min_z, static_cast<double>(z)) : z;
    enc.max_z = any ? std::max(enc.max_z, static_cast<double>(z)) : z;
    any = true;
  }
  enc.offset = enc.min_z;
  // Millimetres when they fit, otherwise the finest step that spans the range in 65534 values.
  enc.scale = std::max(0.001, (enc.max_z - enc.min_z) / 65534.0);
  return enc;
}

Result<std::vector<std::string>> write_floor_maps(const fs::path& mapdir, const FloorMaps& maps) {
  std::vector<std::string> written;
  const auto map_server = [&](const std::string& stem, const formats::Grid2D& grid, bool scale) -> Status {
    formats::MapServerOptions options;
    options.scale_mode = scale;
    if (auto st = formats::write_map_server(mapdir / (stem + ".yaml"), mapdir / (stem + ".pgm"), grid, options); !st) return st;
    written.push_back(stem + ".yaml"), written.push_back(stem + ".pgm");
    return {};
  };
  if (auto st = map_server("floor", maps.occupancy, false); !st) return st.error();
  if (auto st = map_server("floor_prob", maps.occupancy, true); !st) return st.error();
  if (maps.slice) {
    if (auto st = map_server("slice", *maps.slice, false); !st) return st.error();
  }
  // the pictures fill the scan pattern's empty columns; floor_height.png keeps the voxels as they are
  const TopView dense = fill_top_view_gaps(maps.top, maps.occupancy);
  if (auto st = write_png(mapdir / "floor_color.png", render_color_view(maps.occupancy, dense)); !st) return st.error();
  written.push_back("floor_color.png");
  const HeightEncoding enc = height_encoding(maps.top);
  if (auto st = write_png(mapdir / "floor_height.png", render_height(maps.occupancy, maps.top, enc)); !st) return st.error();
  if (auto st = write_height_yaml(mapdir / "floor_height.yaml", maps.occupancy, enc, maps.floor_z); !st) return st.error();
  written.push_back("floor_height.png"), written.push_back("floor_height.yaml");
  if (auto st = write_png(mapdir / "floor_height_view.png", render_height_view(maps.occupancy, dense, maps.floor_z)); !st) {
    return st.error();
  }
  if (auto st = write_png(mapdir / "floor_prob_view.png", render_probability_view(maps.occupancy)); !st) return st.error();
  written.push_back("floor_height_view.png"), written.push_back("floor_prob_view.png");
  return written;
}

Status write_storeys_yaml(const fs::path& path, const std::vector<StoreyEntry>& storeys) {
  return formats::write_file_atomic(path, [&](std::ostream& out) {
    out << "# The storeys of the map, bottom up: floor elevation, the obstacle band of its floor map and the\n"
        << "# heights it owns (a robot pose with z in [from, to) is on it), world z in metres.\n"
        << "storeys:\n";
    for (std::size_t k = 0; k < storeys.size(); ++k) {
      const StoreyEntry& s = storeys[k];
      out << fmt::format("  - index: {}\n    elevation: {:.4f}\n    band: [{:.4f}, {:.4f}]\n    from: {}\n    to: {}\n", k,
                         s.elevation, s.band_min_z, s.band_max_z, yaml_number(s.from_z), yaml_number(s.to_z))
          << fmt::format("    floor_area: {:.2f}\n    map: {}\n", s.area_m2, s.map);
    }
    return Status{};
  });
}

Result<std::vector<StoreyEntry>> read_storeys_yaml(const fs::path& path) {
  const std::string where = path.string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(where);
  } catch (const YAML::BadFile&) {
    return BadInput(fmt::format("{}: cannot open", where));
  } catch (const YAML::Exception& e) {
    return BadInput(fmt::format("{}: line {}: {}", where, e.mark.line + 1, e.msg));
  }
  const YAML::Node list = root.IsMap() ? root["storeys"] : YAML::Node();
  if (!list || !list.IsSequence() || list.size() == 0)
    return BadInput(fmt::format("{}: storeys: expected a non-empty list", where));
  std::vector<StoreyEntry> out;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const YAML::Node n = list[k];
    const auto bad = [&](const std::string& field) {
      return BadInput(fmt::format("{}: line {}: storeys[{}].{}: missing or not a number", where, n.Mark().line + 1, k, field));
    };
    StoreyEntry s;
    try {
      if (!n.IsMap() || !n["elevation"]) return bad("elevation");
      s.elevation = n["elevation"].as<double>();
      if (!n["band"] || !n["band"].IsSequence() || n["band"].size() != 2) return bad("band");
      s.band_min_z = n["band"][0].as<double>(), s.band_max_z = n["band"][1].as<double>();
      if (!n["from"]) return bad("from");
      s.from_z = n["from"].as<double>();
      if (!n["to"]) return bad("to");
      s.to_z = n["to"].as<double>();
      s.area_m2 = n["floor_area"] ? n["floor_area"].as<double>() : 0.0;
      if (!n["map"] || !n["map"].IsScalar()) return BadInput(fmt::format("{}: line {}: storeys[{}].map: missing", where, n.Mark().line + 1, k));
      s.map = n["map"].as<std::string>();
    } catch (const YAML::Exception& e) {
      return BadInput(fmt::format("{}: line {}: storeys[{}]: {}", where, e.mark.line + 1, k, e.msg));
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace texgrid::pipeline
