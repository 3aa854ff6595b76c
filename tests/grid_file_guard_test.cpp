// The grid loaders on damaged files: texgrid checks a grid file's structure before
// OctoMap or OpenVDB parse it, so a truncated, corrupted or hostile file is a kBadInput naming the
// file, never a crash, a hang or a stack overflow.
#include <gtest/gtest.h>

#include <fstream>
#include <memory>
#include <string>

#include "pipeline/grid/octomap/octomap_grid.hpp"
#include "pipeline/grid/octomap/ot_file_check.hpp"
#include "pipeline/grid/openvdb/openvdb_grid.hpp"
#include "pipeline/grid/openvdb/vdb_file_check.hpp"
#include "pipeline/grid/textured_grid.hpp"
#include "testing/temp_dir.hpp"

namespace texgrid::pipeline {
namespace {

constexpr std::size_t kNodeBytes = 22;  // float log-odds, 3 x uint32 color sum, uint32 count, uint8 faces, child bits

class GridFileGuard : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& name, const std::string& bytes) const {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return dir_ / name;
  }
  /// A grid of one short line of points, saved into the test folder.
  std::unique_ptr<TexturedGrid> saved_line_grid(Backend backend) const {
    auto grid = make_textured_grid(backend, GridConfig{});
    formats::ColorCloud cloud;
    for (int i = 0; i < 50; ++i) cloud.points.emplace_back(1.0f + 0.01f * i, 0.5f, 0.2f);
    grid->insert_scan(cloud, formats::Pose3::Identity());
    EXPECT_TRUE(grid->save(dir_).ok());
    return grid;
  }
  /// An OctoMap header, then `nodes` nodes whose child bits are `children(i)`.
  static std::string ot_file(std::size_t size, std::size_t nodes, unsigned char (*children)(std::size_t)) {
    std::string s = "# Octomap OcTree file\n# comment\nid TexturedOcTree\nsize " + std::to_string(size) + "\nres 0.1\ndata\n";
    for (std::size_t i = 0; i < nodes; ++i) {
      s += std::string(kNodeBytes - 1, '\0');
      s += static_cast<char>(children(i));
    }
    return s;
  }
  void expect_bad(Backend backend, const std::filesystem::path& file, const std::string& why) const {
    const auto loaded = load_grid_file(backend, file, GridConfig{});
    ASSERT_FALSE(loaded.ok()) << why;
    EXPECT_EQ(loaded.error().code, ErrorCode::kBadInput) << why;
    EXPECT_NE(loaded.error().message.find(file.filename().string()), std::string::npos) << loaded.error().message;
  }

  testing::TempDir dir_{"guard_test"};
};

TEST_F(GridFileGuard, SavedOctomapFileLoadsAndPassesTheCheck) {
  const auto grid = saved_line_grid(Backend::kOctomap);
  const auto file = dir_ / kOctomapTexturedFile;
  const auto layout = check_textured_ot_file(file, GridConfig{}.max_loaded_voxels);
  ASSERT_TRUE(layout.ok()) << layout.error().message;
  EXPECT_GT(layout.value().nodes, 16u);
  EXPECT_DOUBLE_EQ(layout.value().resolution, 0.05);
  const auto loaded = load_grid_file(Backend::kOctomap, file, GridConfig{});
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
  EXPECT_TRUE(loaded.value() == grid->freeze());
}

TEST_F(GridFileGuard, EmptyTexturedTreeLoads) {
  const auto loaded = load_grid_file(Backend::kOctomap, write("empty.ot", ot_file(0, 0, nullptr)), GridConfig{});
  ASSERT_TRUE(loaded.ok()) << loaded.error().message;
}

TEST_F(GridFileGuard, DamagedOctomapFilesAreRefused) {
  // A chain of single children 40 deep: OctoMap would build nodes below its depth 16.
  expect_bad(Backend::kOctomap, write("deep.ot", ot_file(40, 40, [](std::size_t) -> unsigned char { return 1; })), "deep");
  // Every node claims 8 children and the data stops: OctoMap would read past the end.
  expect_bad(Backend::kOctomap, write("truncated.ot", ot_file(100, 3, [](std::size_t) -> unsigned char { return 0xff; })), "truncated");
  expect_bad(Backend::kOctomap, write("count.ot", ot_file(5, 1, [](std::size_t) -> unsigned char { return 0; })), "size mismatch");
  expect_bad(Backend::kOctomap, write("trailing.ot", ot_file(1, 1, [](std::size_t) -> unsigned char { return 0; }) + "x"), "trailing");
  std::string wrong_id = ot_file(1, 1, [](std::size_t) -> unsigned char { return 0; });
  wrong_id.replace(wrong_id.find("TexturedOcTree"), 14, "CountingOcTree");
  expect_bad(Backend::kOctomap, write("counting.ot", wrong_id), "other tree type");
  for (const char* res : {"res 0\n", "res -1\n", "res nan\n", "res inf\n", "res 1e999\n"}) {
    std::string bad_res = ot_file(1, 1, [](std::size_t) -> unsigned char { return 0; });
    bad_res.replace(bad_res.find("res 0.1\n"), 8, res);
    expect_bad(Backend::kOctomap, write("res.ot", bad_res), res);
  }
  expect_bad(Backend::kOctomap, write("nodata.ot", "# Octomap OcTree file\nid TexturedOcTree\nsize 1\nres 0.1\n"), "no data line");
  expect_bad(Backend::kOctomap, write("long.ot", "# Octomap OcTree file\n" + std::string(100000, '#')), "endless line");
  // Found by fuzzing: an occupied (log-odds > 0) pruned root stands for 8^16 voxels, which loading
  // would list one by one.
  std::string pruned = ot_file(1, 1, [](std::size_t) -> unsigned char { return 0; });
  const float occupied = 2.0f;
  pruned.replace(pruned.size() - kNodeBytes, sizeof occupied, reinterpret_cast<const char*>(&occupied), sizeof occupied);
  const auto file = write("pruned.ot", pruned);
  expect_bad(Backend::kOctomap, file, "pruned occupied root");
  EXPECT_NE(load_grid_file(Backend::kOctomap, file, GridConfig{}).error().message.find("expand to more than"), std::string::npos);
}

TEST_F(GridFileGuard, OctomapFileOverTheVoxelBoundIsRefused) {
  // Found by fuzzing: pruned leaves that together stand for more voxels than loading may list
  // (free ones too: loading lists free space).
  const auto grid = saved_line_grid(Backend::kOctomap);
  const auto file = dir_ / kOctomapTexturedFile;
  const std::size_t voxels = grid->freeze().occupied().size() + grid->freeze().free().size();
  GridConfig tight;
  tight.max_loaded_voxels = voxels - 1;
  const auto refused = load_grid_file(Backend::kOctomap, file, tight);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("expand to more than"), std::string::npos) << refused.error().message;
  tight.max_loaded_voxels = voxels;
  EXPECT_TRUE(load_grid_file(Backend::kOctomap, file, tight).ok());
}

TEST_F(GridFileGuard, DamagedOpenVdbFilesAreRefused) {
  const auto grid = saved_line_grid(Backend::kOpenVdb);
  std::ifstream in(dir_ / grid->file_names().front(), std::ios::binary);
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(good.size(), 200u);
  expect_bad(Backend::kOpenVdb, write("magic.vdb", "XXXX" + good.substr(4)), "magic");
  for (std::size_t cut : {8u, 40u, 120u, static_cast<unsigned>(good.size() / 2), static_cast<unsigned>(good.size() - 1)}) {
    expect_bad(Backend::kOpenVdb, write("cut.vdb", good.substr(0, cut)), "truncated at " + std::to_string(cut));
  }
}

TEST_F(GridFileGuard, OpenVdbGridDataIsCheckedAgainstItsDigest) {
  const auto grid = saved_line_grid(Backend::kOpenVdb);
  const auto saved = dir_ / grid->file_names().front();
  std::ifstream in(saved, std::ios::binary);
  const std::string good((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto message = [](const std::filesystem::path& file) {
    const auto loaded = load_grid_file(Backend::kOpenVdb, file, GridConfig{});
    return loaded.ok() ? std::string() : loaded.error().message;
  };
  // One flipped bit in each of the last bytes (inside the grid trees): refused before OpenVDB reads it.
  for (std::size_t back : {1u, 17u, 200u}) {
    std::string damaged = good;
    damaged[good.size() - back] ^= 0x10;
    const auto file = write("flipped.vdb", damaged);
    EXPECT_NE(message(file).find("does not match the file's digest"), std::string::npos) << message(file);
  }
  // Restamping an intact file changes nothing: it loads as saved.
  const auto copy = write("copy.vdb", good);
  ASSERT_TRUE(stamp_openvdb_digest(copy).ok());
  EXPECT_EQ(message(copy), "");
  EXPECT_TRUE(load_grid_file(Backend::kOpenVdb, copy, GridConfig{}).value() == grid->freeze());
  // A file whose digest entry is gone (another writer) is refused and says why.
  std::string unstamped = good;
  const auto at = unstamped.find(kOpenVdbDigestName);
  ASSERT_NE(at, std::string::npos);
  unstamped[at] = 'X';
  EXPECT_NE(message(write("unstamped.vdb", unstamped)).find("not a grid.vdb written by this texgrid"), std::string::npos);
}

}  // namespace
}  // namespace texgrid::pipeline
