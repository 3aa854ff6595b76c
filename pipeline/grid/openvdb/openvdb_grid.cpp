#include "pipeline/grid/openvdb/openvdb_grid.hpp"

#include <openvdb/openvdb.h>
#include <tbb/parallel_for.h>

#include <mutex>

#include "formats/atomic_file.hpp"
#include "pipeline/grid/scan_update.hpp"

namespace texgrid::pipeline {
namespace {

void initialize_openvdb() {
  static std::once_flag once;
  std::call_once(once, [] { openvdb::initialize(); });
}

openvdb::Coord coord(const VoxelKey& k) { return {k.x, k.y, k.z}; }
VoxelKey key(const openvdb::Coord& c) { return {c.x(), c.y(), c.z()}; }

struct VdbGrids {
  openvdb::FloatGrid::Ptr log_odds = openvdb::FloatGrid::create(0.0f);
  openvdb::Vec3IGrid::Ptr color_sum = openvdb::Vec3IGrid::create(openvdb::Vec3i(0, 0, 0));
  openvdb::Int32Grid::Ptr color_count = openvdb::Int32Grid::create(0);
  openvdb::Int32Grid::Ptr face_mask = openvdb::Int32Grid::create(0);
};

/// Runs fn(begin, end) in parallel over runs of `keys` (sorted x-major) that share a leaf column
/// (x >> 3): distinct runs never write the same leaf, so they may run at once once the leaves exist.
template <class Fn>
void for_each_leaf_column(const std::vector<VoxelKey>& keys, Fn&& fn) {
  std::vector<std::size_t> starts;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (i == 0 || (keys[i].x >> 3) != (keys[i - 1].x >> 3)) starts.push_back(i);
  }
  starts.push_back(keys.size());
  tbb::parallel_for(std::size_t{0}, starts.size() - 1, [&](std::size_t r) { fn(starts[r], starts[r + 1]); });
}

class OpenVdbGrid final : public TexturedGrid {
 public:
  explicit OpenVdbGrid(const GridConfig& config) : TexturedGrid(config) {
    initialize_openvdb();
    name_and_place();
  }
  OpenVdbGrid(const GridConfig& config, VdbGrids grids) : TexturedGrid(config), grids_(std::move(grids)) {}

  FrozenGrid freeze() const override {
    std::vector<OccupiedVoxel> occupied;
    std::vector<FreeVoxel> free;
    auto sum = grids_.color_sum->getConstAccessor();
    auto count = grids_.color_count->getConstAccessor();
    auto faces = grids_.face_mask->getConstAccessor();
    for (auto it = grids_.log_odds->cbeginValueOn(); it; ++it) {
      const openvdb::Coord c = it.getCoord();
      if (!model_.is_occupied(*it)) {
        free.push_back({key(c), *it});
        continue;
      }
      OccupiedVoxel v{key(c), *it, {}};
      const openvdb::Vec3i s = sum.getValue(c);
      v.texture.color_sum = {static_cast<std::uint32_t>(s.x()), static_cast<std::uint32_t>(s.y()),
                             static_cast<std::uint32_t>(s.z())};
      v.texture.color_count = static_cast<std::uint32_t>(count.getValue(c));
      v.texture.face_mask = static_cast<std::uint8_t>(faces.getValue(c));
      occupied.push_back(v);
    }
    return FrozenGrid(config_.resolution, std::move(occupied), std::move(free));
  }

  Status save(const std::filesystem::path& mapdir) const override {
    const auto path = mapdir / kOpenVdbFile;
    return formats::write_path_atomic(path, [&](const std::filesystem::path& temp) -> Status {
      openvdb::MetaMap meta;
      meta.insertMeta("texgrid_resolution", openvdb::DoubleMetadata(config_.resolution));
      meta.insertMeta("prob_hit", openvdb::DoubleMetadata(config_.prob_hit));
      meta.insertMeta("prob_miss", openvdb::DoubleMetadata(config_.prob_miss));
      meta.insertMeta("clamp_min", openvdb::DoubleMetadata(config_.clamp_min));
      meta.insertMeta("clamp_max", openvdb::DoubleMetadata(config_.clamp_max));
      meta.insertMeta("occupied_threshold", openvdb::DoubleMetadata(config_.occupied_threshold));
      const openvdb::GridCPtrVec grids{grids_.log_odds, grids_.color_sum, grids_.color_count, grids_.face_mask};
      try {
        openvdb::io::File file(temp.string());
        file.write(grids, meta);
        file.close();
      } catch (const std::exception& e) {
        return BadInput(path.string() + ": cannot write: " + e.what());
      }
      return {};
    });
  }

  std::vector<std::string> file_names() const override { return {kOpenVdbFile}; }
  std::size_t memory_bytes() const override {
    return grids_.log_odds->memUsage() + grids_.color_sum->memUsage() + grids_.color_count->memUsage() +
           grids_.face_mask->memUsage();
  }
  Backend backend() const override { return Backend::kOpenVdb; }

 protected:
  void apply(const ScanUpdate& update) override {
    apply_misses(update.misses);
    auto lo = grids_.log_odds->getAccessor();
    auto sum = grids_.color_sum->getAccessor();
    auto count = grids_.color_count->getAccessor();
    auto faces = grids_.face_mask->getAccessor();
    for (const HitVoxel& h : update.hits) {
      const openvdb::Coord c = coord(h.key);
      lo.setValueOn(c, model_.updated(lo.getValue(c), true));  // inactive voxels read the background, 0
      const openvdb::Vec3i s = sum.getValue(c);
      VoxelTexture t{{static_cast<std::uint32_t>(s.x()), static_cast<std::uint32_t>(s.y()),
                      static_cast<std::uint32_t>(s.z())},
                     static_cast<std::uint32_t>(count.getValue(c)),
                     static_cast<std::uint8_t>(faces.getValue(c))};
      t.add(h.texture);
      sum.setValueOn(c, openvdb::Vec3i(static_cast<int>(t.color_sum[0]), static_cast<int>(t.color_sum[1]),
                                       static_cast<int>(t.color_sum[2])));
      count.setValueOn(c, static_cast<int>(t.color_count));
      faces.setValueOn(c, t.face_mask);
    }
  }

 private:
  void name_and_place() {
    const double res = config_.resolution;
    auto transform = openvdb::math::Transform::createLinearTransform(res);
    transform->postTranslate(openvdb::Vec3d(0.5 * res));  // voxel key k spans [k, k + 1) * res
    const std::pair<openvdb::GridBase::Ptr, const char*> named[] = {{grids_.log_odds, "log_odds"},
                                                                    {grids_.color_sum, "color_sum"},
                                                                    {grids_.color_count, "color_count"},
                                                                    {grids_.face_mask, "face_mask"}};
    for (const auto& [grid, name] : named) {
      grid->setName(name);
      grid->setTransform(transform->copy());
    }
  }

  // Misses touch millions of voxels: create their leaves first (serial), then update in parallel.
  void apply_misses(const std::vector<VoxelKey>& misses) {
    auto& tree = grids_.log_odds->tree();
    {
      auto acc = grids_.log_odds->getAccessor();
      for (const VoxelKey& k : misses) acc.touchLeaf(coord(k));
    }
    for_each_leaf_column(misses, [&](std::size_t begin, std::size_t end) {
      openvdb::FloatGrid::Accessor acc(tree);
      for (std::size_t i = begin; i < end; ++i) {
        const openvdb::Coord c = coord(misses[i]);
        auto* leaf = acc.probeLeaf(c);
        const auto offset = openvdb::FloatTree::LeafNodeType::coordToOffset(c);
        const float before = leaf->isValueOn(offset) ? leaf->getValue(offset) : 0.0f;
        leaf->setValueOn(offset, model_.updated(before, false));
      }
    });
  }

  VdbGrids grids_;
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

Result<FrozenGrid> load_openvdb_file(const std::filesystem::path& file_path, const GridConfig& config) {
  initialize_openvdb();
  const std::string path = file_path.string();
  if (!std::filesystem::exists(file_path)) return BadInput(path + ": no such file");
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
    VdbGrids grids;
    auto lo = read_named<openvdb::FloatGrid>(file, "log_odds", path);
    auto sum = read_named<openvdb::Vec3IGrid>(file, "color_sum", path);
    auto count = read_named<openvdb::Int32Grid>(file, "color_count", path);
    auto faces = read_named<openvdb::Int32Grid>(file, "face_mask", path);
    for (const Status& s : {lo.status(), sum.status(), count.status(), faces.status()}) {
      if (!s.ok()) return s.error();
    }
    file.close();
    return OpenVdbGrid(loaded, {*lo, *sum, *count, *faces}).freeze();
  } catch (const std::exception& e) {
    return BadInput(path + ": not a readable OpenVDB file: " + e.what());
  }
}

}  // namespace texgrid::pipeline
