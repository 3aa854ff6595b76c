#pragma once
// An OctoMap octree whose nodes carry texgrid's voxel texture, in the spirit of
// octomap::ColorOcTree: log-odds occupancy (OcTreeNode) + color sum, color count, face mask.
// Registered with AbstractOcTree's factory as "TexturedOcTree", so AbstractOcTree::read opens
// its .ot files in any program that links this library. Private to pipeline/grid/octomap/.
#include <octomap/OccupancyOcTreeBase.h>
#include <octomap/OcTreeNode.h>

#include <istream>
#include <ostream>
#include <string>

#include "pipeline/grid/voxel_key.hpp"

namespace texgrid::pipeline {

class TexturedOcTreeNode : public octomap::OcTreeNode {
 public:
  TexturedOcTreeNode() = default;
  TexturedOcTreeNode(const TexturedOcTreeNode& rhs) : octomap::OcTreeNode(rhs), texture_(rhs.texture_) {}
  TexturedOcTreeNode& operator=(const TexturedOcTreeNode&) = delete;

  /// OctoMap compares nodes through NODE::operator== (pruning) and copies via NODE::copyData.
  bool operator==(const TexturedOcTreeNode& rhs) const { return rhs.value == value && rhs.texture_ == texture_; }
  void copyData(const TexturedOcTreeNode& from) {
    octomap::OcTreeNode::copyData(from);
    texture_ = from.texture_;
  }
  const VoxelTexture& texture() const { return texture_; }
  VoxelTexture& texture() { return texture_; }

  /// Per node: float log-odds, then color_sum[3], color_count (uint32 little endian), face_mask (uint8).
  std::istream& readData(std::istream& s);
  std::ostream& writeData(std::ostream& s) const;

 private:
  VoxelTexture texture_;
};

class TexturedOcTree : public octomap::OccupancyOcTreeBase<TexturedOcTreeNode> {
 public:
  explicit TexturedOcTree(double resolution);
  TexturedOcTree* create() const override { return new TexturedOcTree(resolution); }
  std::string getTreeType() const override { return "TexturedOcTree"; }
  /// Only untextured voxels (free space) merge: a voxel that was ever hit stays a leaf at full
  /// depth, so its texture is never shared by a pruned parent.
  bool isNodeCollapsible(const TexturedOcTreeNode* node) const override;
  /// Clamping bounds as log-odds (OccupancyModel's rounded ones; OctoMap's setters take probabilities).
  void set_clamping_log_odds(float min, float max) {
    clamping_thres_min = min;
    clamping_thres_max = max;
  }

 protected:
  /// Puts this tree's prototype into AbstractOcTree's class map once (OctoMap's idiom).
  class StaticMemberInitializer {
   public:
    StaticMemberInitializer();
    void ensureLinking() {}
  };
  static StaticMemberInitializer texturedOcTreeMemberInit;
};

}  // namespace texgrid::pipeline
