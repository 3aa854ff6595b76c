// ROS map_server maps: YAML (image, resolution, origin, negate, occupied_thresh, free_thresh, mode)
// plus the image it names. Pixel -> cell exactly as map_server's image loader does it:
//   occ = (255 - gray) / 255 (after negate); occ > occupied_thresh -> occupied, occ < free_thresh -> free,
//   else unknown. Written trinary: occupied 0, free 254, unknown 205 (what map_saver writes).
// Image row 0 is the top (max y); Grid2D row 0 is the bottom, so rows flip on read and write.
// An origin yaw rotates the image about its lower-left corner; the reader resamples it axis-aligned.
#include "formats/grid2d.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

#include "formats/atomic_file.hpp"
#include "formats/map_server_decode.hpp"
#include "formats/pgm.hpp"
#include "formats/yaml_fields.hpp"

namespace texgrid::formats {
namespace fs = std::filesystem;
namespace {

constexpr std::uint8_t kOccupiedPixel = 0, kFreePixel = 254, kUnknownPixel = 205;

enum class Mode { kTrinary, kScale, kRaw };

struct MapYaml {
  fs::path image;
  double resolution = 0.0;
  double origin[3] = {0, 0, 0};
  bool negate = false;
  double occupied_thresh = 0.65, free_thresh = 0.196;
  Mode mode = Mode::kTrinary;
};

Status read_negate(const YAML::Node& root, const std::string& where, bool& negate) {
  int as_int = 0;
  if (yaml::read_field(root, "negate", as_int, where, /*optional=*/true)) {
    if (as_int != 0 && as_int != 1) return BadInput(fmt::format("{}: field 'negate' must be 0 or 1, got {}", where, as_int));
    negate = as_int == 1;
    return {};
  }
  return yaml::read_field(root, "negate", negate, where, /*optional=*/true);
}

/// The `image` field, resolved against the YAML's folder (an absolute path stays as it is).
Result<fs::path> image_of(const YAML::Node& root, const fs::path& yaml_path) {
  std::string image;
  if (auto st = yaml::read_field(root, "image", image, yaml_path.string()); !st) return st.error();
  const fs::path image_path(image);
  const fs::path dir = yaml_path.has_parent_path() ? yaml_path.parent_path() : fs::path(".");
  return image_path.is_absolute() ? image_path : dir / image_path;
}

Result<MapYaml> parse_map_yaml(const YAML::Node& root, const fs::path& yaml_path) {
  const std::string where = yaml_path.string();
  if (!root.IsMap()) return BadInput(fmt::format("{}: expected a map_server mapping (image, resolution, origin, ...)", where));
  auto image = image_of(root, yaml_path);
  if (!image) return image.error();
  MapYaml m;
  m.image = *image;
  std::string mode = "trinary";
  Status st = yaml::read_field(root, "resolution", m.resolution, where);
  if (st) st = yaml::read_numbers(root, "origin", m.origin, where);
  if (st) st = read_negate(root, where, m.negate);
  if (st) st = yaml::read_field(root, "occupied_thresh", m.occupied_thresh, where);
  if (st) st = yaml::read_field(root, "free_thresh", m.free_thresh, where);
  if (st) st = yaml::read_field(root, "mode", mode, where, /*optional=*/true);
  if (!st) return st.error();
  if (!(m.resolution > 0.0)) return BadInput(fmt::format("{}: field 'resolution' must be > 0, got {}", where, m.resolution));
  if (!(0.0 <= m.free_thresh && m.free_thresh < m.occupied_thresh && m.occupied_thresh <= 1.0))
    return BadInput(fmt::format("{}: thresholds must satisfy 0 <= free_thresh ({}) < occupied_thresh ({}) <= 1", where,
                                m.free_thresh, m.occupied_thresh));
  if (mode == "trinary") m.mode = Mode::kTrinary;
  else if (mode == "scale") m.mode = Mode::kScale;
  else if (mode == "raw") m.mode = Mode::kRaw;
  else return BadInput(fmt::format("{}: field 'mode' must be trinary, scale or raw, got '{}'", where, mode));
  return m;
}

/// One pixel (gray after negate, alpha) -> cell and occupancy probability, as map_server.
Cell classify(const MapYaml& m, double gray, std::uint8_t alpha, float& probability) {
  if (m.mode == Mode::kRaw) {  // pixel values are occupancy percentages 0..100; anything above is unknown
    probability = gray <= 100.0 ? static_cast<float>(gray / 100.0) : 0.5f;
    if (gray > 100.0) return Cell::kUnknown;
    if (gray / 100.0 > m.occupied_thresh) return Cell::kOccupied;
    return gray / 100.0 < m.free_thresh ? Cell::kFree : Cell::kUnknown;
  }
  const double occ = (255.0 - gray) / 255.0;
  probability = alpha == 0 ? 0.5f : static_cast<float>(occ);
  if (occ > m.occupied_thresh) return Cell::kOccupied;
  if (occ < m.free_thresh) return Cell::kFree;
  return Cell::kUnknown;
}

Grid2D to_grid(const MapYaml& m, const GrayImage& image) {
  Grid2D grid;
  grid.width = image.width;
  grid.height = image.height;
  grid.resolution = m.resolution;
  grid.origin = Eigen::Vector2d(m.origin[0], m.origin[1]);
  grid.cells.resize(static_cast<std::size_t>(grid.width) * grid.height);
  if (m.mode != Mode::kTrinary) grid.occupancy_probability.resize(grid.cells.size());
  for (int row = 0; row < image.height; ++row) {
    const int iy = image.height - 1 - row;  // image top row = max y
    for (int ix = 0; ix < image.width; ++ix) {
      const std::size_t p = static_cast<std::size_t>(row) * image.width + ix;
      const double gray = m.negate ? 255.0 - image.pixels[p] : image.pixels[p];
      const std::uint8_t alpha = image.alpha.empty() ? 255 : image.alpha[p];
      float probability = 0.0f;
      grid.at(ix, iy) = classify(m, gray, alpha, probability);
      if (!grid.occupancy_probability.empty())
        grid.occupancy_probability[static_cast<std::size_t>(iy) * grid.width + ix] = probability;
    }
  }
  return grid;
}

/// map_server's origin yaw turns the image about its lower-left corner. Grid2D is axis-aligned, so
/// the rotated map is resampled (nearest cell) onto the axis-aligned grid that covers it; cells outside
/// the image are unknown.
Grid2D rotate_grid(const Grid2D& in, double yaw) {
  const Eigen::Rotation2Dd R(yaw);
  const double w = in.width * in.resolution, h = in.height * in.resolution;
  Eigen::Vector2d lo = in.origin, hi = in.origin;
  for (const Eigen::Vector2d& corner : {Eigen::Vector2d(w, 0), Eigen::Vector2d(0, h), Eigen::Vector2d(w, h)}) {
    const Eigen::Vector2d p = in.origin + R * corner;
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  Grid2D out;
  out.resolution = in.resolution;
  out.origin = lo;
  out.width = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) / in.resolution - 1e-9)));
  out.height = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) / in.resolution - 1e-9)));
  out.cells.assign(static_cast<std::size_t>(out.width) * out.height, Cell::kUnknown);
  if (!in.occupancy_probability.empty()) out.occupancy_probability.assign(out.cells.size(), 0.5f);
  const Eigen::Rotation2Dd R_inv = R.inverse();
  for (int iy = 0; iy < out.height; ++iy) {
    for (int ix = 0; ix < out.width; ++ix) {
      const Eigen::Vector2d local = R_inv * (out.cell_center(ix, iy) - in.origin);
      const int sx = static_cast<int>(std::floor(local.x() / in.resolution));
      const int sy = static_cast<int>(std::floor(local.y() / in.resolution));
      if (!in.in_bounds(sx, sy)) continue;
      const std::size_t c = static_cast<std::size_t>(iy) * out.width + ix, src = static_cast<std::size_t>(sy) * in.width + sx;
      out.cells[c] = in.cells[src];
      if (!out.occupancy_probability.empty()) out.occupancy_probability[c] = in.occupancy_probability[src];
    }
  }
  return out;
}

GrayImage to_image(const Grid2D& grid, bool scale) {
  GrayImage image;
  image.width = grid.width;
  image.height = grid.height;
  image.pixels.resize(grid.cells.size());
  for (int iy = 0; iy < grid.height; ++iy) {
    const int row = grid.height - 1 - iy;
    for (int ix = 0; ix < grid.width; ++ix) {
      const std::size_t c = static_cast<std::size_t>(iy) * grid.width + ix;
      std::uint8_t v = kUnknownPixel;
      if (scale && grid.cells[c] != Cell::kUnknown) {
        const double p = std::clamp(static_cast<double>(grid.occupancy_probability[c]), 0.0, 1.0);
        v = static_cast<std::uint8_t>(std::lround((1.0 - p) * 255.0));
      } else if (grid.cells[c] == Cell::kOccupied) {
        v = kOccupiedPixel;
      } else if (grid.cells[c] == Cell::kFree) {
        v = kFreePixel;
      }
      image.pixels[static_cast<std::size_t>(row) * grid.width + ix] = v;
    }
  }
  return image;
}

}  // namespace

fs::path floor_yaml(const fs::path& yaml_or_dir) {
  std::error_code ec;
  return fs::is_directory(yaml_or_dir, ec) ? yaml_or_dir / kFloorYaml : yaml_or_dir;
}

Result<fs::path> map_server_image(const fs::path& yaml_path) {
  auto root = yaml::load_file(yaml_path);
  if (!root) return root.error();
  return image_of(*root, yaml_path);
}

Result<Grid2D> read_map_server_with(const fs::path& yaml_path, const GrayImageReader& read_image) {
  auto root = yaml::load_file(yaml_path);
  if (!root) return root.error();
  auto m = parse_map_yaml(*root, yaml_path);
  if (!m) return m.error();
  auto image = read_image(m->image);
  if (!image) return BadInput(fmt::format("{}: image: {}", yaml_path.string(), image.error().message));
  Grid2D grid = to_grid(*m, *image);
  return std::abs(m->origin[2]) > 1e-9 ? rotate_grid(grid, m->origin[2]) : grid;
}

Status write_map_server(const fs::path& yaml_path, const fs::path& pgm_path, const Grid2D& grid,
                        const MapServerOptions& options) {
  const std::string where = yaml_path.string();
  if (grid.width < 1 || grid.height < 1 || grid.cells.size() != static_cast<std::size_t>(grid.width) * grid.height)
    return BadInput(fmt::format("{}: grid {} x {} does not match its {} cells", where, grid.width, grid.height, grid.cells.size()));
  if (!(grid.resolution > 0.0)) return BadInput(fmt::format("{}: grid resolution must be > 0", where));
  const bool scale = options.scale_mode;
  if (scale && grid.occupancy_probability.size() != grid.cells.size())
    return BadInput(fmt::format("{}: mode scale needs occupancy_probability for every cell", where));
  const GrayImage image = to_image(grid, scale);
  if (auto st = write_file_atomic(pgm_path, [&](std::ostream& out) {
        write_pgm(out, image);
        return Status{};
      });
      !st)
    return st;
  const fs::path yaml_dir = yaml_path.has_parent_path() ? yaml_path.parent_path() : fs::path(".");
  const fs::path pgm_dir = pgm_path.has_parent_path() ? pgm_path.parent_path() : fs::path(".");
  std::error_code ec;
  const fs::path image_field = fs::equivalent(yaml_dir, pgm_dir, ec) ? pgm_path.filename()
                                                                     : fs::relative(pgm_path, yaml_dir, ec);
  return write_file_atomic(yaml_path, [&](std::ostream& out) {
    out << fmt::format("image: {}\nmode: {}\nresolution: {}\norigin: [{}, {}, 0.0]\nnegate: 0\noccupied_thresh: {}\nfree_thresh: {}\n",
                       image_field.generic_string(), scale ? "scale" : "trinary", grid.resolution, grid.origin.x(),
                       grid.origin.y(), options.occupied_thresh, options.free_thresh);
    return Status{};
  });
}

}  // namespace texgrid::formats
