#include "pipeline/grid/octomap/ot_file_check.hpp"

#include <bit>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "pipeline/grid/octomap/ot_surface_section.hpp"
#include "pipeline/grid/voxel_key.hpp"

namespace texgrid::pipeline {
namespace {

constexpr std::size_t kMaxHeaderLines = 64;
constexpr std::size_t kMaxLineBytes = 256;
constexpr std::size_t kTreeDepth = 16;  // OctoMap's tree_depth: leaves sit at depth 16
/// TexturedOcTreeNode::readData: float log-odds, color_sum[3], color_count, face_mask; then the
/// child bit byte OctoMap writes after every node.
constexpr std::size_t kNodeBytes = sizeof(float) + sizeof(VoxelTexture::color_sum) +
                                   sizeof(VoxelTexture::color_count) + sizeof(VoxelTexture::face_mask) + 1;

/// One header line without its '\n'; false at the end of the file or past kMaxLineBytes.
bool read_line(std::istream& in, std::string& line) {
  line.clear();
  for (int c = in.get(); c != std::char_traits<char>::eof(); c = in.get()) {
    if (c == '\n') return true;
    if (line.size() == kMaxLineBytes) return false;
    line.push_back(static_cast<char>(c));
  }
  return false;
}

bool parse_uint(const std::string& text, std::uint64_t max, std::uint64_t& value) {
  if (text.empty() || text.size() > 10 || text.find_first_not_of("0123456789") != std::string::npos) return false;
  value = std::stoull(text);
  return value <= max;
}

bool parse_resolution(const std::string& text, double& value) {
  if (text.empty() || text.size() > 64) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(value) && value > 0.0;
}

struct Header {
  std::string id;
  std::uint64_t size = 0;
  double res = 0.0;
  bool has_size = false;
};

/// OctoMap's header: the magic first line, then `# comments`, `id`, `size`, `res`, up to `data`.
Status read_header(std::istream& in, const std::string& path, Header& header) {
  std::string line;
  if (!read_line(in, line) || line.rfind("# Octomap OcTree file", 0) != 0) {
    return BadInput(path + ": line 1: not an OctoMap .ot file (expected '# Octomap OcTree file')");
  }
  for (std::size_t number = 2; number <= kMaxHeaderLines; ++number) {
    const std::string where = path + ": line " + std::to_string(number) + ": ";
    if (!read_line(in, line)) return BadInput(where + "header ends before its 'data' line");
    if (line.empty() || line[0] == '#') continue;
    if (line == "data") return {};
    const auto space = line.find(' ');
    const std::string key = line.substr(0, space);
    const std::string value = space == std::string::npos ? "" : line.substr(space + 1);
    if (key == "id" && !value.empty() && value.find(' ') == std::string::npos) {
      header.id = value;
    } else if (key == "size" && parse_uint(value, 0xffffffffu, header.size)) {
      header.has_size = true;
    } else if (key == "res" && parse_resolution(value, header.res)) {
    } else {
      return BadInput(where + "bad header line '" + line + "' (expected id, size, res or data)");
    }
  }
  return BadInput(path + ": no 'data' line in the first " + std::to_string(kMaxHeaderLines) + " header lines");
}

/// Walks the depth-first node stream; returns the number of nodes.
Result<std::uint64_t> walk_nodes(std::istream& in, const std::string& path, std::uint64_t data_offset,
                                 std::uint64_t max_nodes, std::uint64_t max_voxels) {
  std::vector<unsigned> pending;  // per open ancestor: children not read yet
  std::uint64_t nodes = 0, voxels = 0;
  char node[kNodeBytes];
  do {
    if (nodes == max_nodes) return BadInput(path + ": more nodes than the header's size " + std::to_string(max_nodes));
    const std::uint64_t at = data_offset + nodes * kNodeBytes;
    if (!in.read(node, kNodeBytes)) return BadInput(path + ": byte " + std::to_string(at) + ": tree data ends inside node " + std::to_string(nodes));
    ++nodes;
    const auto children = static_cast<unsigned char>(node[kNodeBytes - 1]);
    if (children != 0) {
      if (pending.size() == kTreeDepth) return BadInput(path + ": byte " + std::to_string(at) + ": node below OctoMap's depth 16");
      pending.push_back(static_cast<unsigned>(std::popcount(children)));
      continue;
    }
    // A leaf above depth 16 (a pruned region) stands for 8^(16 - depth) voxels, and loading lists
    // every voxel: bound that before OctoMap builds the tree or we allocate for it.
    voxels += std::uint64_t{1} << (3 * (kTreeDepth - pending.size()));
    if (voxels > max_voxels)
      return BadInput(path + ": byte " + std::to_string(at) + ": leaves expand to more than " +
                      std::to_string(max_voxels) + " voxels (GridConfig::max_loaded_voxels)");
    while (!pending.empty() && --pending.back() == 0) pending.pop_back();
  } while (!pending.empty());
  return nodes;
}

}  // namespace

Result<OtFileLayout> check_textured_ot_file(const std::filesystem::path& file, std::uint64_t max_voxels) {
  const std::string path = file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) return BadInput(path + ": cannot open");
  Header header;
  if (Status s = read_header(in, path, header); !s.ok()) return s.error();
  if (header.id != "TexturedOcTree") return BadInput(path + ": octree type '" + header.id + "', expected TexturedOcTree");
  if (!header.has_size || !(header.res > 0.0)) return BadInput(path + ": header lacks 'size' or a positive 'res'");
  OtFileLayout layout;
  layout.resolution = header.res;
  layout.data_offset = static_cast<std::uint64_t>(in.tellg());
  if (header.size > 0) {
    auto nodes = walk_nodes(in, path, layout.data_offset, header.size, max_voxels);
    if (!nodes.ok()) return nodes.error();
    layout.nodes = nodes.value();
    if (layout.nodes != header.size) {
      return BadInput(path + ": header says " + std::to_string(header.size) + " nodes, the data holds " + std::to_string(layout.nodes));
    }
  }
  if (in.peek() == std::char_traits<char>::eof()) return layout;  // no surface section (older files)
  const std::uint64_t tree_end = layout.data_offset + layout.nodes * kNodeBytes;
  const std::string where = path + ": byte " + std::to_string(tree_end) + ": ";
  std::string line;
  const std::string tag = std::string(kSurfaceSectionTag) + " ";
  if (!read_line(in, line) || line.rfind(tag, 0) != 0 || !parse_uint(line.substr(tag.size()), max_voxels, layout.surfaces) ||
      layout.surfaces == 0) {
    return BadInput(where + "unexpected bytes after the tree (expected '" + tag + "N' with 0 < N <= " +
                    std::to_string(max_voxels) + ")");
  }
  layout.surfaces_offset = static_cast<std::uint64_t>(in.tellg());
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(file, ec);
  if (ec || size != layout.surfaces_offset + layout.surfaces * kSurfaceRecordBytes) {
    return BadInput(where + "surface section of " + std::to_string(layout.surfaces) + " records is " +
                    std::to_string(size - layout.surfaces_offset) + " bytes long, expected " +
                    std::to_string(layout.surfaces * kSurfaceRecordBytes));
  }
  return layout;
}

}  // namespace texgrid::pipeline
