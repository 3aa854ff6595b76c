#include "pipeline/grid/openvdb/openvdb_grid.hpp"

#include <openvdb/openvdb.h>
#include <tbb/parallel_for.h>

#include <mutex>
#include <optional>
#include <string>

#include "formats/atomic_file.hpp"
#include "pipeline/grid/openvdb/key_order.hpp"
#include "pipeline/grid/openvdb/vdb_file_check.hpp"
#include "pipeline/grid/grid_from_voxels.hpp"
#include "pipeline/grid/scan_update.hpp"

namespace texgrid::pipeline {
namespace {

void initialize_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::Coord coord(const VoxelKey& k) { return {k.x, k.y, k.z}; }
VoxelKey key(const openvdb::Coord& c) { return {c.x(), c.y(), c.z()}; }

/// The grids of a grid.vdb file (header comment).
struct VdbGrids {
  openvdb::FloatGrid::Ptr log_odds = openvdb::FloatGrid::create(0.0f);
  openvdb::Vec3IGrid::Ptr color_sum = openvdb::Vec3IGrid::create(openvdb::Vec3i(0, 0, 0));
  openvdb::Int32Grid::Ptr color_count = openvdb::Int32Grid::create(0);
  openvdb::Int32Grid::Ptr face_mask = openvdb::Int32Grid::create(0);
  /// VoxelSurface's moments; files written before texgrid kept them have none (empty here).
  openvdb::Int32Grid::Ptr point_count = openvdb::Int32Grid::create(0);
  openvdb::Vec3IGrid::Ptr position_sum = openvdb::Vec3IGrid::create(openvdb::Vec3i(0, 0, 0));
  openvdb::Vec3IGrid::Ptr position_square = openvdb::Vec3IGrid::create(openvdb::Vec3i(0, 0, 0));
  openvdb::Vec3IGrid::Ptr position_cross = openvdb::Vec3IGrid::create(openvdb::Vec3i(0, 0, 0));
};

openvdb::Vec3i to_vec(const std::array<std::uint32_t, 3>& a) {
  return {static_cast<int>(a[0]), static_cast<int>(a[1]), static_cast<int>(a[2])};
}
std::array<std::uint32_t, 3> to_array(const openvdb::Vec3i& v) {
  return {static_cast<std::uint32_t>(v.x()), static_cast<std::uint32_t>(v.y()), static_cast<std::uint32_t>(v.z())};
}

/// The read-only map from a log-odds grid, texture_at(coord) (nullptr: never hit) and
/// surface_at(coord) (a VoxelSurface). The voxels are listed in key order (no sort) unless the
/// grid holds active tiles.
template <class TextureAt, class SurfaceAt>
FrozenGrid freeze_grids(const openvdb::FloatGrid& log_odds, const OccupancyModel& model, double resolution,
                        TextureAt&& texture_at, SurfaceAt&& surface_at) {
  std::vector<OccupiedVoxel> occupied;
  std::vector<FreeVoxel> free;
  free.reserve(log_odds.tree().activeVoxelCount());  // an upper bound; untouched pages cost nothing
  const auto add = [&](const openvdb::Coord& c, float value) {
    if (!model.is_occupied(value)) {
      free.push_back({key(c), value});
      return;
    }
    const VoxelTexture* t = texture_at(c);
    occupied.push_back({key(c), value, t != nullptr ? *t : VoxelTexture{}, surface_at(c)});
  };
  const auto leaves = leaves_by_origin(log_odds.tree());
  if (!leaves.empty()) {
    for_each_active_in_key_order(leaves, [&](std::size_t i, unsigned offset) {
      add(leaves[i]->offsetToGlobalCoord(offset), leaves[i]->getValue(offset));
    });
  } else {
    for (auto it = log_odds.cbeginValueOn(); it; ++it) add(it.getCoord(), *it);
  }
  return FrozenGrid(resolution, std::move(occupied), std::move(free));
}

/// The file's grids as a map (load_openvdb_file); kBadInput for surface sums no points can give.
Result<FrozenGrid> freeze_file_grids(const VdbGrids& grids, const GridConfig& config, const std::string& path) {
  auto sum = grids.color_sum->getConstAccessor();
  auto count = grids.color_count->getConstAccessor();
  auto faces = grids.face_mask->getConstAccessor();
  auto points = grids.point_count->getConstAccessor();
  auto position_sum = grids.position_sum->getConstAccessor();
  auto position_square = grids.position_square->getConstAccessor();
  auto position_cross = grids.position_cross->getConstAccessor();
  VoxelTexture scratch;
  std::optional<openvdb::Coord> implausible;
  FrozenGrid grid = freeze_grids(
      *grids.log_odds, OccupancyModel(config), config.resolution,
      [&](const openvdb::Coord& c) {
        if (!count.isValueOn(c)) return static_cast<const VoxelTexture*>(nullptr);
        const openvdb::Vec3i s = sum.getValue(c);
        scratch = {to_array(s), static_cast<std::uint32_t>(count.getValue(c)), static_cast<std::uint8_t>(faces.getValue(c))};
        return static_cast<const VoxelTexture*>(&scratch);
      },
      [&](const openvdb::Coord& c) {
        VoxelSurface s;  // count 0 where the voxel has none (or the file no surface grids)
        if (!points.isValueOn(c)) return s;
        s.count = static_cast<std::uint32_t>(points.getValue(c));
        s.sum = to_array(position_sum.getValue(c));
        s.square = to_array(position_square.getValue(c));
        s.cross = to_array(position_cross.getValue(c));
        if (!s.plausible() && !implausible) implausible = c;
        return s;
      });
  if (implausible) {
    return BadInput(path + ": grid 'point_count' / 'position_*' at voxel (" + std::to_string(implausible->x()) + ", " +
                    std::to_string(implausible->y()) + ", " + std::to_string(implausible->z()) +
                    "): sums that no points give");
  }
  return grid;
}

/// While building, a hit voxel's texture lives in a table, found through an Int32 index grid
/// (table row + 1; 0 = never hit): 4 bytes per voxel of a touched leaf instead of the 20 of the
/// file's three texture grids, which save() writes out.
class OpenVdbGrid final : public TexturedGrid {
 public:
  explicit OpenVdbGrid(const GridConfig& config) : TexturedGrid(config) {
    initialize_openvdb();
    log_odds_->setName("log_odds");
    log_odds_->setTransform(transform());
  }

  FrozenGrid freeze() const override {
    auto index = texture_index_->getConstAccessor();
    return freeze_grids(
        *log_odds_, model_, config_.resolution,
        [&](const openvdb::Coord& c) {
          const int row = index.getValue(c);
          return row > 0 ? &textures_[static_cast<std::size_t>(row - 1)] : nullptr;
        },
        [&](const openvdb::Coord& c) {
          const int row = index.getValue(c);
          return row > 0 ? surfaces_[static_cast<std::size_t>(row - 1)] : VoxelSurface{};
        });
  }

  Status save(const std::filesystem::path& mapdir) const override {
    const auto path = mapdir / kOpenVdbFile;
    const VdbGrids grids = file_grids();
    return formats::write_path_atomic(path, [&](const std::filesystem::path& temp) -> Status {
      openvdb::MetaMap meta;
      meta.insertMeta("texgrid_resolution", openvdb::DoubleMetadata(config_.resolution));
      meta.insertMeta("prob_hit", openvdb::DoubleMetadata(config_.prob_hit));
      meta.insertMeta("prob_miss", openvdb::DoubleMetadata(config_.prob_miss));
      meta.insertMeta("clamp_min", openvdb::DoubleMetadata(config_.clamp_min));
      meta.insertMeta("clamp_max", openvdb::DoubleMetadata(config_.clamp_max));
      meta.insertMeta("occupied_threshold", openvdb::DoubleMetadata(config_.occupied_threshold));
      meta.insertMeta(kOpenVdbDigestName, openvdb::StringMetadata(std::string(16, '0')));  // stamped below
      const openvdb::GridCPtrVec out{grids.log_odds,    grids.color_sum,    grids.color_count,     grids.face_mask,
                                     grids.point_count, grids.position_sum, grids.position_square, grids.position_cross};
      try {
        openvdb::io::File file(temp.string());
        file.write(out, meta);
        file.close();
      } catch (const std::exception& e) {
        return BadInput(path.string() + ": cannot write: " + e.what());
      }
      return stamp_openvdb_digest(temp);
    });
  }

  std::vector<std::string> file_names() const override { return {kOpenVdbFile}; }
  std::size_t memory_bytes() const override {
    return log_odds_->memUsage() + texture_index_->memUsage() + textures_.capacity() * sizeof(VoxelTexture) +
           surfaces_.capacity() * sizeof(VoxelSurface);
  }
  Backend backend() const override { return Backend::kOpenVdb; }

  // insert_scan only ever creates leaves it sets voxels on and never prunes, so setting the same
  // voxels gives the same tree.
  void assign(const std::vector<GridVoxel>& voxels) {
    log_odds_->clear();
    texture_index_->clear();
    textures_.clear();
    surfaces_.clear();
    auto lo = log_odds_->getAccessor();
    auto index = texture_index_->getAccessor();
    for (const GridVoxel& v : voxels) {
      const openvdb::Coord c = coord(v.key);
      lo.setValueOn(c, v.log_odds);
      if (!v.hit) continue;
      textures_.push_back(v.texture);
      surfaces_.push_back(v.surface);
      index.setValueOn(c, static_cast<int>(textures_.size()));
    }
  }

 protected:
  void apply(const ScanUpdate& update) override {
    apply_misses(update.misses);
    auto lo = log_odds_->getAccessor();
    auto index = texture_index_->getAccessor();
    for (const HitVoxel& h : update.hits) {  // sorted by key: table rows are deterministic
      const openvdb::Coord c = coord(h.key);
      lo.setValueOn(c, model_.updated(lo.getValue(c), true));  // inactive voxels read the background, 0
      const int row = index.getValue(c);
      if (row > 0) {
        textures_[static_cast<std::size_t>(row - 1)].add(h.texture);
        surfaces_[static_cast<std::size_t>(row - 1)].add(h.surface);
        continue;
      }
      textures_.push_back({});
      textures_.back().add(h.texture);
      surfaces_.push_back({});
      surfaces_.back().add(h.surface);
      index.setValueOn(c, static_cast<int>(textures_.size()));
    }
  }

 private:
  openvdb::math::Transform::Ptr transform() const {
    const double res = config_.resolution;
    auto t = openvdb::math::Transform::createLinearTransform(res);
    t->postTranslate(openvdb::Vec3d(0.5 * res));  // voxel key k spans [k, k + 1) * res
    return t;
  }

  /// The file's four grids: log_odds shared, the texture grids filled from the table.
  VdbGrids file_grids() const {
    VdbGrids g;
    g.log_odds = log_odds_;
    auto sum = g.color_sum->getAccessor();
    auto count = g.color_count->getAccessor();
    auto faces = g.face_mask->getAccessor();
    auto points = g.point_count->getAccessor();
    auto position_sum = g.position_sum->getAccessor();
    auto position_square = g.position_square->getAccessor();
    auto position_cross = g.position_cross->getAccessor();
    for (auto it = texture_index_->cbeginValueOn(); it; ++it) {
      const openvdb::Coord c = it.getCoord();
      const VoxelTexture& t = textures_[static_cast<std::size_t>(*it - 1)];
      sum.setValueOn(c, openvdb::Vec3i(static_cast<int>(t.color_sum[0]), static_cast<int>(t.color_sum[1]),
                                       static_cast<int>(t.color_sum[2])));
      count.setValueOn(c, static_cast<int>(t.color_count));
      faces.setValueOn(c, t.face_mask);
      const VoxelSurface& s = surfaces_[static_cast<std::size_t>(*it - 1)];
      if (s.count == 0) continue;
      points.setValueOn(c, static_cast<int>(s.count));
      position_sum.setValueOn(c, to_vec(s.sum));
      position_square.setValueOn(c, to_vec(s.square));
      position_cross.setValueOn(c, to_vec(s.cross));
    }
    const std::pair<openvdb::GridBase::Ptr, const char*> named[] = {
        {g.color_sum, "color_sum"},         {g.color_count, "color_count"},       {g.face_mask, "face_mask"},
        {g.point_count, "point_count"},     {g.position_sum, "position_sum"},     {g.position_square, "position_square"},
        {g.position_cross, "position_cross"}};
    for (const auto& [grid, name] : named) {
      grid->setName(name);
      grid->setTransform(transform());
    }
    return g;
  }

  // Misses come as 8^3 blocks, each one OpenVDB leaf: touch every leaf once (serial, the tree
  // changes shape), then update the leaves' values and masks in parallel (no two blocks share one).
  void apply_misses(const std::vector<VoxelBlock>& misses) {
    using Leaf = openvdb::FloatTree::LeafNodeType;
    std::vector<Leaf*> leaves(misses.size());
    {
      auto acc = log_odds_->getAccessor();
      for (std::size_t i = 0; i < misses.size(); ++i) leaves[i] = acc.touchLeaf(coord(misses[i].origin));
    }
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, misses.size(), 16), [&](const auto& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        float* values = leaves[i]->buffer().data();
        auto& mask = leaves[i]->getValueMask();
        misses[i].for_each([&](unsigned offset) {
          const float before = mask.isOn(offset) ? values[offset] : 0.0f;  // inactive: background
          values[offset] = model_.updated(before, false);
          mask.setOn(offset);
        });
      }
    });
  }

  openvdb::FloatGrid::Ptr log_odds_ = openvdb::FloatGrid::create(0.0f);
  openvdb::Int32Grid::Ptr texture_index_ = openvdb::Int32Grid::create(0);
  std::vector<VoxelTexture> textures_;  ///< one row per voxel ever hit, in order of first hit
  std::vector<VoxelSurface> surfaces_;  ///< the same rows' position moments
};

template <class GridT>
Result<typename GridT::Ptr> read_named(openvdb::io::File& file, const std::string& name, const std::string& path) {
  if (!file.hasGrid(name)) return BadInput(path + ": no grid named '" + name + "'");
  auto grid = openvdb::gridPtrCast<GridT>(file.readGrid(name));
  if (!grid) return BadInput(path + ": grid '" + name + "' has the wrong value type");
  return grid;
}

double meta_or(const openvdb::MetaMap& meta, const std::string& name, double fallback) {
  const auto value = meta.getMetadata<openvdb::DoubleMetadata>(name);
  return value ? value->value() : fallback;
}

}  // namespace

std::unique_ptr<TexturedGrid> make_openvdb_grid(const GridConfig& config) {
  return std::make_unique<OpenVdbGrid>(config);
}

std::unique_ptr<TexturedGrid> make_openvdb_grid_from(const GridConfig& config, const std::vector<GridVoxel>& voxels) {
  auto grid = std::make_unique<OpenVdbGrid>(config);
  grid->assign(voxels);
  return grid;
}

Result<FrozenGrid> load_openvdb_file(const std::filesystem::path& file_path, const GridConfig& config) {
  initialize_openvdb();
  const std::string path = file_path.string();
  if (!std::filesystem::exists(file_path)) return BadInput(path + ": no such file");
  if (Status checked = check_openvdb_file(file_path); !checked.ok()) return checked.error();  // before OpenVDB trusts it
  try {
    openvdb::io::File file(path);
    file.open();
    const auto meta = file.getMetadata();
    GridConfig loaded = config;
    loaded.resolution = meta_or(*meta, "texgrid_resolution", -1.0);
    if (!(loaded.resolution > 0.0)) return BadInput(path + ": metadata 'texgrid_resolution' missing or not positive");
    loaded.prob_hit = meta_or(*meta, "prob_hit", config.prob_hit);
    loaded.prob_miss = meta_or(*meta, "prob_miss", config.prob_miss);
    loaded.clamp_min = meta_or(*meta, "clamp_min", config.clamp_min);
    loaded.clamp_max = meta_or(*meta, "clamp_max", config.clamp_max);
    loaded.occupied_threshold = meta_or(*meta, "occupied_threshold", config.occupied_threshold);
    auto lo = read_named<openvdb::FloatGrid>(file, "log_odds", path);
    auto sum = read_named<openvdb::Vec3IGrid>(file, "color_sum", path);
    auto count = read_named<openvdb::Int32Grid>(file, "color_count", path);
    auto faces = read_named<openvdb::Int32Grid>(file, "face_mask", path);
    for (const Status& s : {lo.status(), sum.status(), count.status(), faces.status()}) {
      if (!s.ok()) return s.error();
    }
    VdbGrids grids;
    grids.log_odds = *lo, grids.color_sum = *sum, grids.color_count = *count, grids.face_mask = *faces;
    if (file.hasGrid("point_count")) {  // files before the surfaces have none: voxel centres
      auto points = read_named<openvdb::Int32Grid>(file, "point_count", path);
      auto position_sum = read_named<openvdb::Vec3IGrid>(file, "position_sum", path);
      auto position_square = read_named<openvdb::Vec3IGrid>(file, "position_square", path);
      auto position_cross = read_named<openvdb::Vec3IGrid>(file, "position_cross", path);
      for (const Status& s : {points.status(), position_sum.status(), position_square.status(), position_cross.status()}) {
        if (!s.ok()) return s.error();
      }
      grids.point_count = *points, grids.position_sum = *position_sum;
      grids.position_square = *position_square, grids.position_cross = *position_cross;
    }
    file.close();
    return freeze_file_grids(grids, loaded, path);
  } catch (const std::exception& e) {
    return BadInput(path + ": not a readable OpenVDB file: " + e.what());
  }
}

}  // namespace texgrid::pipeline
