#include "pipeline/grid/octomap/ot_surface_section.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace texgrid::pipeline {
namespace {

static_assert(std::endian::native == std::endian::little, "the section is written in the machine's byte order");

void put(char*& at, std::uint32_t value) {
  std::memcpy(at, &value, 4);
  at += 4;
}
std::uint32_t get(const char*& at) {
  std::uint32_t value = 0;
  std::memcpy(&value, at, 4);
  at += 4;
  return value;
}

}  // namespace

void write_surface_section(std::ostream& out, const SurfaceTable& surfaces) {
  std::vector<std::pair<VoxelKey, VoxelSurface>> rows;
  for (const auto& [key, s] : surfaces)
    if (s.count > 0) rows.emplace_back(key, s);
  if (rows.empty()) return;
  std::sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  out << kSurfaceSectionTag << ' ' << rows.size() << '\n';
  std::array<char, kSurfaceRecordBytes> record{};
  for (const auto& [key, s] : rows) {
    char* at = record.data();
    for (int a = 0; a < 3; ++a) put(at, static_cast<std::uint32_t>(key[a]));
    put(at, s.count);
    for (const auto* part : {&s.sum, &s.square, &s.cross})
      for (const std::uint32_t v : *part) put(at, v);
    out.write(record.data(), record.size());
  }
}

Result<SurfaceTable> read_surface_section(const std::filesystem::path& file, const OtFileLayout& layout) {
  SurfaceTable table;
  if (layout.surfaces == 0) return table;
  const std::string path = file.string();
  std::ifstream in(file, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(layout.surfaces_offset));
  table.reserve(static_cast<std::size_t>(layout.surfaces));
  std::array<char, kSurfaceRecordBytes> record{};
  VoxelKey previous{};
  for (std::uint64_t i = 0; i < layout.surfaces; ++i) {
    const std::string where = path + ": byte " + std::to_string(layout.surfaces_offset + i * kSurfaceRecordBytes) +
                              " (surface record " + std::to_string(i) + "): ";
    if (!in.read(record.data(), record.size())) return BadInput(where + "cannot read");
    const char* at = record.data();
    VoxelKey key;
    for (int a = 0; a < 3; ++a) key[a] = static_cast<std::int32_t>(get(at));
    VoxelSurface s;
    s.count = get(at);
    for (auto* part : {&s.sum, &s.square, &s.cross})
      for (std::uint32_t& v : *part) v = get(at);
    for (int a = 0; a < 3; ++a)
      if (key[a] < -kMaxKey - 1 || key[a] > kMaxKey) return BadInput(where + "voxel key outside OctoMap's range");
    if (i > 0 && !(previous < key)) return BadInput(where + "voxel keys not in increasing order");
    if (s.count == 0 || !s.plausible()) return BadInput(where + "sums that no points give");
    previous = key;
    table.emplace(key, s);
  }
  return table;
}

}  // namespace texgrid::pipeline
