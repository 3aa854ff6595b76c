#include "pipeline/grid/octomap/textured_octree.hpp"

namespace texgrid::pipeline {

std::istream& TexturedOcTreeNode::readData(std::istream& s) {
  s.read(reinterpret_cast<char*>(&value), sizeof(value));
  s.read(reinterpret_cast<char*>(texture_.color_sum.data()), sizeof(texture_.color_sum));
  s.read(reinterpret_cast<char*>(&texture_.color_count), sizeof(texture_.color_count));
  s.read(reinterpret_cast<char*>(&texture_.face_mask), sizeof(texture_.face_mask));
  return s;
}

std::ostream& TexturedOcTreeNode::writeData(std::ostream& s) const {
  s.write(reinterpret_cast<const char*>(&value), sizeof(value));
  s.write(reinterpret_cast<const char*>(texture_.color_sum.data()), sizeof(texture_.color_sum));
  s.write(reinterpret_cast<const char*>(&texture_.color_count), sizeof(texture_.color_count));
  s.write(reinterpret_cast<const char*>(&texture_.face_mask), sizeof(texture_.face_mask));
  return s;
}

TexturedOcTree::TexturedOcTree(double resolution) : OccupancyOcTreeBase<TexturedOcTreeNode>(resolution) {
  texturedOcTreeMemberInit.ensureLinking();
}

bool TexturedOcTree::isNodeCollapsible(const TexturedOcTreeNode* node) const {
  if (!OccupancyOcTreeBase<TexturedOcTreeNode>::isNodeCollapsible(node)) return false;
  return getNodeChild(node, 0)->texture() == VoxelTexture{};  // all 8 children equal the first
}

TexturedOcTree::StaticMemberInitializer::StaticMemberInitializer() {
  auto* tree = new TexturedOcTree(0.1);  // owned by AbstractOcTree's class map for the process' life
  tree->clearKeyRays();
  AbstractOcTree::registerTreeType(tree);
}

TexturedOcTree::StaticMemberInitializer TexturedOcTree::texturedOcTreeMemberInit;

}  // namespace texgrid::pipeline
