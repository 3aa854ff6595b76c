#include "pipeline/grid/octomap/octomap_grid.hpp"

#include <octomap/ColorOcTree.h>
#include <octomap/OcTree.h>

#include <fstream>

#include "formats/atomic_file.hpp"
#include "pipeline/grid/octomap/ot_file_check.hpp"
#include "pipeline/grid/octomap/ot_surface_section.hpp"
#include "pipeline/grid/octomap/textured_octree.hpp"
#include "pipeline/grid/grid_from_voxels.hpp"
#include "pipeline/grid/scan_update.hpp"

namespace texgrid::pipeline {
namespace {

constexpr int kOffset = 32768;  // OctoMap's tree_max_val at depth 16: texgrid key 0 = OctoMap key 32768
constexpr unsigned kDepth = 16;

octomap::OcTreeKey okey(const VoxelKey& k) {
  return {static_cast<octomap::key_type>(k.x + kOffset), static_cast<octomap::key_type>(k.y + kOffset),
          static_cast<octomap::key_type>(k.z + kOffset)};
}
VoxelKey vkey(const octomap::OcTreeKey& k) { return {k[0] - kOffset, k[1] - kOffset, k[2] - kOffset}; }

void configure(octomap::AbstractOccupancyOcTree& tree, const GridConfig& config) {
  tree.setProbHit(config.prob_hit);
  tree.setProbMiss(config.prob_miss);
  tree.setClampingThresMin(config.clamp_min);
  tree.setClampingThresMax(config.clamp_max);
  tree.setOccupancyThres(config.occupied_threshold);
}

/// Stock OctoMap trees that copy a TexturedOcTree node for node (they reach the protected root).
template <class Tree>
class Export : public Tree {
 public:
  using Node = typename Tree::NodeType;
  explicit Export(const TexturedOcTree& source, const GridConfig& config) : Tree(source.getResolution()) {
    configure(*this, config);
    if (source.getRoot() == nullptr) return;
    this->root = new Node();
    this->tree_size = 1;
    copy(source, source.getRoot(), this->root);
  }

  /// writeBinary(filename) without OctoMap's debug line on stderr: the same maximum-likelihood
  /// conversion, pruning, header and data (AbstractOccupancyOcTree::writeBinaryConst's layout).
  bool write_binary(const std::filesystem::path& file) {
    std::ofstream out(file, std::ios::binary);
    this->toMaxLikelihood();
    this->prune();
    out << Tree::binaryFileHeader << "\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
        << "id " << this->getTreeType() << "\nsize " << this->size() << "\nres " << this->getResolution() << "\ndata\n";
    this->writeBinaryData(out);
    out.close();
    return static_cast<bool>(out);
  }

 private:
  void copy(const TexturedOcTree& source, const TexturedOcTreeNode* from, Node* to) {
    to->setLogOdds(from->getLogOdds());
    if constexpr (std::is_same_v<Node, octomap::ColorOcTreeNode>) {
      const VoxelTexture& t = from->texture();
      if (t.color_count > 0) {
        const auto mean = [&](int c) { return static_cast<std::uint8_t>((t.color_sum[c] + t.color_count / 2) / t.color_count); };
        to->setColor(mean(0), mean(1), mean(2));
      }
    }
    for (unsigned i = 0; i < 8; ++i) {
      if (source.nodeChildExists(from, i)) copy(source, source.getNodeChild(from, i), this->createNodeChild(to, i));
    }
  }
};

class OctomapGrid final : public TexturedGrid {
 public:
  explicit OctomapGrid(const GridConfig& config) : TexturedGrid(config), tree_(config.resolution) {
    configure(tree_, config);
    tree_.set_clamping_log_odds(model_.clamp_min, model_.clamp_max);
  }

  FrozenGrid freeze() const override { return freeze_tree(tree_, config_, surfaces_); }

  static FrozenGrid freeze_tree(const TexturedOcTree& tree, const GridConfig& config, const SurfaceTable& surfaces) {
    const OccupancyModel model(config);
    std::vector<OccupiedVoxel> occupied;
    std::vector<FreeVoxel> free;
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
      const float value = it->getLogOdds();
      const VoxelKey k = vkey(it.getKey());
      if (it.getDepth() == kDepth) {
        if (model.is_occupied(value)) {
          const auto s = surfaces.find(k);
          occupied.push_back({k, value, it->texture(), s != surfaces.end() ? s->second : VoxelSurface{}});
        } else {
          free.push_back({k, value});
        }
        continue;
      }
      // A pruned node (untextured, see isNodeCollapsible) stands for size^3 equal voxels; its key
      // is its centre key.
      const int size = 1 << (kDepth - it.getDepth()), half = size / 2;
      for (int dx = -half; dx < half; ++dx) {
        for (int dy = -half; dy < half; ++dy) {
          for (int dz = -half; dz < half; ++dz) {
            const VoxelKey v{k.x + dx, k.y + dy, k.z + dz};
            if (model.is_occupied(value)) {
              occupied.push_back({v, value, it->texture(), {}});  // untextured: never hit
            } else {
              free.push_back({v, value});
            }
          }
        }
      }
    }
    return FrozenGrid(config.resolution, std::move(occupied), std::move(free));
  }

  Status save(const std::filesystem::path& mapdir) const override {
    const auto failed = [](const std::filesystem::path& p) { return BadInput(p.string() + ": cannot write octree"); };
    const auto textured = mapdir / kOctomapTexturedFile;
    Status s = formats::write_path_atomic(textured, [&](const std::filesystem::path& temp) -> Status {
      std::ofstream out(temp, std::ios::binary);
      if (!tree_.write(out)) return failed(textured);
      write_surface_section(out, surfaces_);  // after the tree: OctoMap's readers stop before it
      out.close();
      return out ? Status() : failed(textured);
    });
    if (!s.ok()) return s;
    const auto color = mapdir / kOctomapColorFile;
    s = formats::write_path_atomic(color, [&](const std::filesystem::path& temp) -> Status {
      Export<octomap::ColorOcTree> tree(tree_, config_);
      if (tree.getRoot() != nullptr) tree.updateInnerOccupancy();  // inner colors for octovis; crashes when empty
      return tree.write(temp.string()) ? Status() : failed(color);
    });
    if (!s.ok()) return s;
    const auto binary = mapdir / kOctomapBinaryFile;
    return formats::write_path_atomic(binary, [&](const std::filesystem::path& temp) -> Status {
      Export<octomap::OcTree> tree(tree_, config_);
      return tree.write_binary(temp) ? Status() : failed(binary);
    });
  }

  std::vector<std::string> file_names() const override {
    return {kOctomapTexturedFile, kOctomapColorFile, kOctomapBinaryFile};
  }
  std::size_t memory_bytes() const override {
    return tree_.memoryUsage() + surfaces_.size() * (sizeof(SurfaceTable::value_type) + 2 * sizeof(void*)) +
           surfaces_.bucket_count() * sizeof(void*);  // the table's nodes and buckets
  }
  Backend backend() const override { return Backend::kOctomap; }

  // The tree insert_scan leaves is the fully pruned tree of its leaf values (every scan ends with
  // updateInnerOccupancy and prune), so setting the leaves and pruning once gives the same tree.
  void assign(const std::vector<GridVoxel>& voxels) {
    tree_.clear();
    surfaces_.clear();
    for (const GridVoxel& v : voxels) {
      TexturedOcTreeNode* node = tree_.setNodeValue(okey(v.key), v.log_odds, true);
      if (!v.hit) continue;
      node->texture() = v.texture;
      surfaces_[v.key] = v.surface;
    }
    tree_.updateInnerOccupancy();
    tree_.prune();
  }

 protected:
  void apply(const ScanUpdate& update) override {
    // Lazy updates (no inner-node bookkeeping per voxel); inner nodes and pruning once per scan.
    for (const VoxelBlock& b : update.misses) {
      b.for_each([&](unsigned offset) { tree_.updateNode(okey(b.key_at(offset)), model_.miss, true); });
    }
    for (const HitVoxel& h : update.hits) {
      TexturedOcTreeNode* node = tree_.updateNode(okey(h.key), model_.hit, true);
      node->texture().add(h.texture);  // a hit voxel is a full-depth leaf (never pruned)
      surfaces_[h.key].add(h.surface);
    }
    tree_.updateInnerOccupancy();
    tree_.prune();
  }

 private:
  TexturedOcTree tree_;
  SurfaceTable surfaces_;  ///< per voxel ever hit (as the tree's textures, kept beside the nodes)
};

}  // namespace

std::unique_ptr<TexturedGrid> make_octomap_grid(const GridConfig& config) {
  return std::make_unique<OctomapGrid>(config);
}

std::unique_ptr<TexturedGrid> make_octomap_grid_from(const GridConfig& config, const std::vector<GridVoxel>& voxels) {
  auto grid = std::make_unique<OctomapGrid>(config);
  grid->assign(voxels);
  return grid;
}

Result<FrozenGrid> load_octomap_file(const std::filesystem::path& file, const GridConfig& config) {
  const std::string path = file.string();
  if (!std::filesystem::exists(file)) return BadInput(path + ": no such file");
  // OctoMap's own reader trusts the file (unbounded recursion, reads past the end): check first,
  // then hand OctoMap exactly the node stream the check walked.
  const auto layout = check_textured_ot_file(file, config.max_loaded_voxels);
  if (!layout.ok()) return layout.error();
  TexturedOcTree tree(layout.value().resolution);
  if (layout.value().nodes > 0) {
    std::ifstream in(file, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(layout.value().data_offset));
    if (!in || !tree.readData(in)) return BadInput(path + ": cannot read the tree data");
  }
  auto surfaces = read_surface_section(file, layout.value());  // none in files before texgrid kept them
  if (!surfaces.ok()) return surfaces.error();
  GridConfig loaded = config;
  loaded.resolution = tree.getResolution();
  return OctomapGrid::freeze_tree(tree, loaded, *surfaces);
}

}  // namespace texgrid::pipeline
