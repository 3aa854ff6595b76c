// The one voxel vocabulary and file digest: packing keeps keys apart and ordered, the hash agrees
// across the three spellings of a voxel, and the digest is standard FNV-1a 64 (map.yaml keeps it).
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "formats/file_digest.hpp"
#include "formats/voxel_key.hpp"
#include "testing/temp_dir.hpp"

namespace texgrid {
namespace {

TEST(VoxelKey, PackingKeepsNeighboursApartAndOrdersLikeTheKeys) {
  std::set<std::uint64_t> packed;
  for (int x = -2; x <= 2; ++x)
    for (int y = -2; y <= 2; ++y)
      for (int z = -2; z <= 2; ++z) packed.insert(formats::pack_voxel_key(x, y, z));
  EXPECT_EQ(packed.size(), 125u);
  EXPECT_LT(formats::pack_voxel_key(-1, 5, 5), formats::pack_voxel_key(0, -5, -5));
  EXPECT_LT(formats::pack_voxel_key(formats::VoxelKey{3, -1, 9}), formats::pack_voxel_key(formats::VoxelKey{3, 0, -9}));
  // the layout the neighbour grid and KLD histogram always used: offset 2^20, x in bits 42..62
  EXPECT_EQ(formats::pack_voxel_key(-3, 7, 0), ((std::uint64_t(-3 + (1 << 20)) << 42) | (std::uint64_t(7 + (1 << 20)) << 21) |
                                                std::uint64_t(1 << 20)));
  EXPECT_TRUE(formats::voxel_key_fits(-(1 << 20), 0, (1 << 20) - 1));
  EXPECT_FALSE(formats::voxel_key_fits(1 << 20, 0, 0));
  EXPECT_FALSE(formats::voxel_key_fits(0, 1 << 19, 0, 20));
  EXPECT_EQ(formats::pack_voxel_key(1, 2, 3, 20) >> 60, 0u) << "20 bits per axis leave the top 4 bits clear";
}

TEST(VoxelKey, KeyOfAPointAndOneHashForEverySpelling) {
  EXPECT_EQ(formats::voxel_key_of({0.12, -0.01, 0.05}, 0.05), (formats::VoxelKey{2, -1, 1}));
  EXPECT_EQ(formats::voxel_coordinate(-0.0001, 0.5), -1);
  const formats::VoxelKeyHash hash;
  EXPECT_EQ(hash(formats::VoxelKey{4, -7, 11}), hash(Eigen::Vector3i(4, -7, 11)));
  EXPECT_EQ(hash(formats::VoxelKey{4, -7, 11}), hash(std::array<std::int32_t, 3>{4, -7, 11}));
  EXPECT_NE(hash(formats::VoxelKey{1, 0, 0}), hash(formats::VoxelKey{0, 1, 0}));
}

TEST(FileDigest, IsStandardFnv1a64AndChains) {
  EXPECT_EQ(formats::fnv1a64(""), formats::kFnv1a64Offset);
  EXPECT_EQ(formats::digest_hex(formats::fnv1a64("hello")), "a430d84680aabd0b");
  EXPECT_EQ(formats::fnv1a64("lo", formats::fnv1a64("hel")), formats::fnv1a64("hello"));
  const testing::TempDir dir("file_digest");
  std::ofstream(dir.path() / "a.txt") << "hello";
  const auto d = formats::fnv1a64_of_file(dir.path() / "a.txt");
  ASSERT_TRUE(d.ok()) << d.error().message;
  EXPECT_EQ(*d, formats::fnv1a64("hello"));
  const auto missing = formats::fnv1a64_of_file(dir.path() / "missing.txt");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("missing.txt"), std::string::npos);
}

}  // namespace
}  // namespace texgrid
