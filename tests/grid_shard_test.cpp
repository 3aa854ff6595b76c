// Sharded builds: parts of the scans (and of space) built apart and merged give the map one build
// of all the scans gives, byte for byte in every file, on both backends; bad part files are errors
// naming the file and the byte.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "formats/cloud_io.hpp"
#include "formats/scan_set.hpp"
#include "pipeline/grid/clamped_shift.hpp"
#include "pipeline/grid/grid_part.hpp"
#include "pipeline/grid/grid_part_file.hpp"
#include "pipeline/grid/map_dir.hpp"
#include "pipeline/grid/textured_grid.hpp"
#include "testing/grid_scenes.hpp"
#include "testing/temp_dir.hpp"
#include "testing/texgrid_cli.hpp"

namespace texgrid::pipeline {
namespace {

namespace fs = std::filesystem;
using testing::slurp;

const Backend kBackends[] = {Backend::kOpenVdb, Backend::kOctomap};

/// Six stations in the default AnalyticBoxRoom: the three shared ones and three more.
std::vector<Eigen::Vector3d> stations() {
  std::vector<Eigen::Vector3d> s(std::begin(testing::kRoomStations), std::end(testing::kRoomStations));
  s.insert(s.end(), {{-2.2, 1.6, 2.0}, {2.3, -1.7, 0.6}, {0.1, 0.4, 1.9}});
  return s;
}

struct Scan {
  formats::ColorCloud cloud;
  formats::Pose3 pose;
};
std::vector<Scan> room_scans(std::size_t points) {
  std::vector<Scan> scans;
  std::uint64_t seed = 21;
  for (const Eigen::Vector3d& s : stations())
    scans.push_back({testing::scan_room(testing::AnalyticBoxRoom{}, s, points, 0.006, seed++), testing::at(s)});
  return scans;
}

/// Clamps that bind after two or three updates, so that update order matters for many voxels.
GridConfig tight_clamps() {
  GridConfig c;
  c.clamp_min = 0.3;
  c.clamp_max = 0.9;
  return c;
}

const std::vector<MapInput> kInputs = {{"scans.yaml", "0123456789abcdef"}};

/// The scan set file, then scans [begin, end) (names only: nothing reads them).
std::vector<MapInput> inputs_of(std::size_t begin, std::size_t end) {
  std::vector<MapInput> inputs = kInputs;
  for (std::size_t k = begin; k < end; ++k) inputs.push_back({fmt::format("scans/{}.ply", k), "00000000000000aa"});
  return inputs;
}

void expect_same_files(const fs::path& a, const fs::path& b, const std::vector<std::string>& names, const std::string& what) {
  for (const std::string& name : names) {
    const std::string x = slurp(a / name), y = slurp(b / name);
    EXPECT_FALSE(x.empty()) << what << ": " << name;
    EXPECT_TRUE(x == y) << what << ": " << name << " differs (" << x.size() << " vs " << y.size() << " bytes)";
  }
}

std::vector<std::string> map_files(const TexturedGrid& grid) {
  std::vector<std::string> names = grid.file_names();
  names.insert(names.end(), {kMapYaml, kVoxelsPly});
  return names;
}

TEST(ClampedShift, ComposesLikeSequentialClampedUpdates) {
  const std::int64_t lo = -130000, hi = 227000, hit = 55530, miss = -26573;
  const std::int64_t sequence[] = {miss, miss, miss, miss, miss, miss, hit, hit, hit, hit, hit, miss, hit, miss, miss};
  for (std::size_t cut = 0; cut <= std::size(sequence); ++cut) {
    ClampedShift first, second;
    std::int64_t x = 0, unclamped = 0;
    for (std::size_t i = 0; i < std::size(sequence); ++i) {
      const ClampedShift step = ClampedShift::update(sequence[i], lo, hi);
      (i < cut ? first : second) = (i < cut ? first : second).then(step);
      x = step(x);
      unclamped += sequence[i];
    }
    EXPECT_EQ(first.then(second)(0), x) << "cut after " << cut;
    EXPECT_NE(std::min(std::max(unclamped, lo), hi), x) << "the order-blind sum clamped once differs";
  }
}

TEST(OccupancyModel, UpdatesAndClampsAreMultiplesOf2ToTheMinus16) {
  const OccupancyModel model{GridConfig{}};
  for (const float v : {model.hit, model.miss, model.clamp_min, model.clamp_max}) {
    EXPECT_EQ(v * 65536.0f, std::round(v * 65536.0f)) << v;
  }
  EXPECT_NEAR(model.hit, log_odds(0.7), 1.0 / 131072.0);
  EXPECT_NEAR(model.clamp_min, log_odds(0.12), 1.0 / 131072.0);
}

/// How a build is split: shards of the scans, each in tile groups of tiles `tile_voxels` a side.
struct Split {
  std::uint32_t shards = 1;
  std::int32_t tile_voxels = 0;
  std::uint32_t tile_groups = 1;
};

/// Builds the scans whole and split each way (through the part files), and compares every merged
/// map's files with the whole build's byte for byte.
void expect_merges_equal_whole(Backend backend, const GridConfig& config, const std::vector<Scan>& scans,
                               const std::vector<Split>& splits) {
  const testing::TempDir dir("grid_shard");
  auto whole = make_textured_grid(backend, config);
  for (const Scan& s : scans) whole->insert_scan(s.cloud, s.pose);
  const FrozenGrid whole_frozen = whole->freeze();
  ASSERT_TRUE(write_map(dir / "whole", *whole, whole_frozen, inputs_of(0, scans.size())).ok());
  for (const Split& split : splits) {
    const std::string what = fmt::format("{}: {} shards, {} tile groups of {} voxels", to_string(backend),
                                         split.shards, split.tile_groups, split.tile_voxels);
    std::vector<GridPart> parts;
    std::vector<std::string> names;
    for (std::uint32_t t = 0; t < split.tile_groups; ++t) {
      for (std::uint32_t i = 0; i < split.shards; ++i) {
        const TileScope tiles{split.tile_voxels, t, split.tile_groups};
        const auto [begin, end] = shard_scan_range(scans.size(), i, split.shards);
        GridPartBuilder builder(config, tiles);
        for (std::size_t k = begin; k < end; ++k) builder.insert_scan(scans[k].cloud, scans[k].pose);
        GridPart part{config, begin, end, scans.size(), tiles, inputs_of(begin, end), builder.voxels()};
        const fs::path file = dir / fmt::format("part_{}_{}.txgpart", t, i);
        ASSERT_TRUE(write_grid_part(file, part).ok());
        auto back = read_grid_part(file);
        ASSERT_TRUE(back.ok()) << back.error().message;
        parts.push_back(std::move(*back));
        names.push_back(file.string());
      }
    }
    std::reverse(parts.begin(), parts.end());  // the order parts are given in does not matter
    std::reverse(names.begin(), names.end());
    auto merged = merge_grid_parts(parts, names);
    ASSERT_TRUE(merged.ok()) << merged.error().message;
    EXPECT_EQ(merged->capped, 0u);
    auto grid = make_textured_grid_from(backend, merged->config, merged->voxels);
    const FrozenGrid merged_frozen = grid->freeze();
    ASSERT_TRUE(write_map(dir / "merged", *grid, merged_frozen, merged->inputs).ok());
    EXPECT_TRUE(merged_frozen == whole_frozen) << what;
    expect_same_files(dir / "whole", dir / "merged", map_files(*whole), what);
  }
}

TEST(ShardedBuild, MergedShardsEqualTheWholeBuildByteForByte) {
  const auto scans = room_scans(6000);
  for (Backend backend : kBackends) {
    expect_merges_equal_whole(backend, tight_clamps(), scans, {{1}, {2}, {3}});
    expect_merges_equal_whole(backend, GridConfig{}, scans, {{3}});
  }
}

TEST(ShardedBuild, TiledShardsEqualTheWholeBuildAndKeepOnlyTheirTiles) {
  const auto scans = room_scans(6000);
  for (Backend backend : kBackends) expect_merges_equal_whole(backend, tight_clamps(), scans, {{2, 20, 3}, {1, 7, 2}});
  // A tile group holds about its share of the voxels.
  GridPartBuilder all(tight_clamps(), {}), one(tight_clamps(), {20, 1, 3});
  for (const Scan& s : scans) all.insert_scan(s.cloud, s.pose), one.insert_scan(s.cloud, s.pose);
  EXPECT_LT(one.voxel_count(), all.voxel_count() * 2 / 3);
  EXPECT_GT(one.voxel_count(), all.voxel_count() / 10);
}

// The same merge without the clamped shift (log-odds of the shards summed, clamped once) is not
// the whole build: what the test above would catch.
TEST(ShardedBuild, SummingTheShardsLogOddsWouldNotBeExact) {
  const auto scans = room_scans(6000);
  const GridConfig config = tight_clamps();
  GridPartBuilder a(config, {}), b(config, {});
  for (std::size_t k = 0; k < scans.size(); ++k) (k < 3 ? a : b).insert_scan(scans[k].cloud, scans[k].pose);
  const auto va = a.voxels(), vb = b.voxels();
  const OccupancyModel model(config);
  const std::int64_t lo = log_odds_units(model.clamp_min), hi = log_odds_units(model.clamp_max);
  std::size_t differ = 0;
  for (std::size_t i = 0, j = 0; i < va.size() && j < vb.size();) {
    if (va[i].key < vb[j].key) {
      ++i;
    } else if (vb[j].key < va[i].key) {
      ++j;
    } else {
      const std::int64_t exact = va[i].occupancy.then(vb[j].occupancy)(0);
      const std::int64_t summed = std::clamp(va[i].occupancy(0) + vb[j].occupancy(0), lo, hi);
      differ += exact != summed ? 1 : 0;
      ++i, ++j;
    }
  }
  EXPECT_GT(differ, 10u);
}

TEST(GridPartFile, DamagedPartsAreErrorsNamingTheFileAndTheByte) {
  const testing::TempDir dir("grid_part_bad");
  GridPartBuilder builder(GridConfig{}, {});
  const auto scans = room_scans(3000);
  builder.insert_scan(scans[0].cloud, scans[0].pose);
  const GridPart part{GridConfig{}, 0, 1, 1, {}, {kInputs[0], {"scans/a.ply", "fedcba9876543210"}}, builder.voxels()};
  const fs::path good = dir / "good.txgpart";
  ASSERT_TRUE(write_grid_part(good, part).ok());
  const std::string bytes = slurp(good);
  const auto write = [&](const std::string& name, const std::string& content) {
    std::ofstream(dir / name, std::ios::binary) << content;
    return dir / name;
  };
  struct Case {
    std::string name, content, message;
  };
  std::string flipped = bytes;
  flipped[bytes.size() / 2] ^= 0x10;
  std::string version = bytes;
  version[8] = 9;
  const std::vector<Case> cases = {
      {"empty", "", "byte 0"},
      {"magic", "PLY\n" + bytes.substr(4), "byte 0: not a texgrid part file"},
      {"version", version, "byte 8: part file version 9"},
      {"truncated", bytes.substr(0, bytes.size() - 50), "voxels need"},
      {"header_only", bytes.substr(0, 40), "file ends inside the grid parameters"},
      {"flipped", flipped, "checksum mismatch"},
  };
  for (const Case& c : cases) {
    const fs::path file = write(c.name + ".txgpart", c.content);
    auto read = read_grid_part(file);
    ASSERT_FALSE(read.ok()) << c.name;
    EXPECT_NE(read.error().message.find(file.string()), std::string::npos) << read.error().message;
    EXPECT_NE(read.error().message.find(c.message), std::string::npos) << c.name << ": " << read.error().message;
  }
  auto ok = read_grid_part(good);
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  EXPECT_EQ(ok->voxels.size(), part.voxels.size());
}

TEST(GridPartMerge, GapsOverlapsAndMixedScanSetsAreRefused) {
  const auto make = [](std::uint64_t begin, std::uint64_t end, std::string hash = "0123456789abcdef") {
    GridPart p;
    p.scan_begin = begin, p.scan_end = end, p.scan_count = 4;
    p.inputs = {{"scans.yaml", hash}};
    for (std::uint64_t i = begin; i < end; ++i) p.inputs.push_back({"s" + std::to_string(i), "0000000000000000"});
    return p;
  };
  const std::vector<std::string> names = {"a.part", "b.part"};
  EXPECT_TRUE(merge_grid_parts({make(0, 2), make(2, 4)}, names).ok());
  auto gap = merge_grid_parts({make(0, 1), make(2, 4)}, names);
  ASSERT_FALSE(gap.ok());
  EXPECT_NE(gap.error().message.find("b.part: scans 3..4 of 4"), std::string::npos) << gap.error().message;
  auto overlap = merge_grid_parts({make(0, 3), make(2, 4)}, names);
  ASSERT_FALSE(overlap.ok());
  EXPECT_NE(overlap.error().message.find("overlap"), std::string::npos) << overlap.error().message;
  auto missing_end = merge_grid_parts({make(0, 2), make(0, 2)}, names);
  EXPECT_FALSE(missing_end.ok());
  auto other_set = merge_grid_parts({make(0, 2), make(2, 4, "ffffffffffffffff")}, names);
  ASSERT_FALSE(other_set.ok());
  EXPECT_NE(other_set.error().message.find("b.part: from another scan set"), std::string::npos);
}

// The commands end to end: `build --shard` parts merged with `merge` are the `build` map's files.
class ShardCommands : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(dir_ / "scans");
    formats::ScanSet set;
    set.base_dir = dir_;
    const auto scans = room_scans(8000);
    for (std::size_t i = 0; i < 4; ++i) {
      const std::string id = "scan_0" + std::to_string(i);
      ASSERT_TRUE(formats::write_cloud(dir_ / "scans" / (id + ".ply"), scans[i].cloud).ok());
      set.scans.push_back({id, "scans/" + id + ".ply", scans[i].pose});
    }
    ASSERT_TRUE(formats::write_scan_set(dir_ / "scans.yaml", set).ok());
  }
  int texgrid(const std::string& args) const {
    return testing::run_shell("cd " + dir_.string() + " && " + testing::texgrid_binary() + " -q " + args + " > out.txt 2> err.txt");
  }
  std::string err() const { return slurp(dir_ / "err.txt"); }
  testing::TempDir dir_{"shard_cli"};
};

TEST_F(ShardCommands, MergedPartsAreTheBuildsFilesOnBothBackends) {
  for (const std::string backend : {"openvdb", "octomap"}) {
    ASSERT_EQ(texgrid("build scans.yaml -o whole_" + backend + " --backend " + backend), 0) << err();
    const std::vector<std::string> names =
        backend == "openvdb" ? std::vector<std::string>{"grid.vdb", "map.yaml", "voxels.ply"}
                             : std::vector<std::string>{"grid_textured.ot", "grid.ot", "grid.bt", "map.yaml", "voxels.ply"};
    for (const int n : {1, 3}) {
      std::string parts;
      for (int i = 1; i <= n; ++i) {
        const std::string part = fmt::format("part_{}_{}.txgpart", i, n);
        ASSERT_EQ(texgrid(fmt::format("build scans.yaml --shard {}/{} -o {}", i, n, part)), 0) << err();
        parts += " " + part;
      }
      const std::string merged = fmt::format("merged_{}_{}", backend, n);
      ASSERT_EQ(texgrid("merge" + parts + " -o " + merged + " --backend " + backend), 0) << err();
      expect_same_files(dir_ / ("whole_" + backend), dir_ / merged, names, merged);
    }
  }
  // Two shards, each in two tile groups of 1 m tiles: four parts.
  std::string parts;
  for (int i = 1; i <= 2; ++i)
    for (int t = 1; t <= 2; ++t) {
      const std::string part = fmt::format("tiled_{}_{}.txgpart", i, t);
      ASSERT_EQ(texgrid(fmt::format("build scans.yaml --shard {}/2 --tile-size 1 --tile {}/2 -o {}", i, t, part)), 0)
          << err();
      parts += " " + part;
    }
  ASSERT_EQ(texgrid("merge" + parts + " -o merged_tiled"), 0) << err();
  expect_same_files(dir_ / "whole_openvdb", dir_ / "merged_tiled", {"grid.vdb", "map.yaml", "voxels.ply"}, "tiled");
}

TEST_F(ShardCommands, BadShardsAndPartsExit2) {
  EXPECT_EQ(texgrid("build scans.yaml --shard 0/2 -o p.txgpart"), 1);  // bad usage
  EXPECT_NE(err().find("--shard 0/2"), std::string::npos) << err();
  EXPECT_EQ(texgrid("build scans.yaml --shard 3/2 -o p.txgpart"), 1);
  EXPECT_EQ(texgrid("build scans.yaml --shard 1/2 --tile 1/2 -o p.txgpart"), 1);  // no --tile-size
  EXPECT_FALSE(fs::exists(dir_ / "p.txgpart"));
  ASSERT_EQ(texgrid("build scans.yaml --shard 1/2 -o a.txgpart"), 0) << err();
  EXPECT_EQ(texgrid("merge a.txgpart -o m"), 2);  // scans 3..4 missing
  EXPECT_NE(err().find("end at scan 2 of 4"), std::string::npos) << err();
  std::string bytes = slurp(dir_ / "a.txgpart");
  bytes[bytes.size() - 20] ^= 1;
  std::ofstream(dir_ / "bad.txgpart", std::ios::binary) << bytes;
  EXPECT_EQ(texgrid("merge bad.txgpart -o m"), 2);
  EXPECT_NE(err().find("bad.txgpart: byte"), std::string::npos) << err();
  EXPECT_FALSE(fs::exists(dir_ / "m" / "map.yaml"));
}

}  // namespace
}  // namespace texgrid::pipeline
