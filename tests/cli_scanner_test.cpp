// The scanner formats from the command line: info on E57, LAS and PTX (scans, poses, images, LAS
// header and offset), convert to and from them (georeferencing kept), LAZ refused, ingest e57 and
// ptx into scan sets that `build` runs on unchanged, and a scans.yaml naming one scan of an E57.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <fmt/format.h>

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "formats/cloud_io.hpp"
#include "formats/e57.hpp"
#include "formats/las.hpp"
#include "formats/scan_set.hpp"
#include "testing/data_paths.hpp"
#include "testing/poses_fixtures.hpp"

namespace texgrid {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

class CliScannerTest : public ::testing::Test {
 protected:
  RunResult texgrid(const std::string& args) {
    const auto out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string cmd = std::string("'") + TEXGRID_BINARY + "' " + args + " > '" + out.string() + "' 2> '" + err.string() + "'";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, testing::read_text(out), testing::read_text(err)};
  }
  std::string p(const std::string& name) const { return "'" + (dir_ / name).string() + "'"; }
  nlohmann::json info(const std::string& name) {
    const RunResult r = texgrid("info --json " + p(name));
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out, nullptr, false);
  }
  /// A room-sized colored cloud: 4 m x 3 m floor and a wall, 2 cm spacing.
  static formats::ColorCloud room() {
    formats::ColorCloud c;
    for (int i = 0; i < 200; ++i)
      for (int j = 0; j < 150; ++j) {
        c.points.emplace_back(0.02f * i, 0.02f * j, 0.f);
        c.colors.push_back({std::uint8_t(i), std::uint8_t(j), 128});
        if (j < 100) {
          c.points.emplace_back(0.02f * i, 3.f, 0.02f * j);
          c.colors.push_back({200, 50, std::uint8_t(j)});
        }
      }
    return c;
  }
  testing::TempDir dir_;
};

TEST_F(CliScannerTest, ConvertPlyToE57AndLasAndBack) {
  const formats::ColorCloud cloud = room();
  ASSERT_TRUE(formats::write_cloud(dir_ / "room.ply", cloud).ok());
  for (const char* ext : {"e57", "las"}) {
    const RunResult to = texgrid(fmt::format("convert {} {}", p("room.ply"), p(std::string("room.") + ext)));
    ASSERT_EQ(to.exit_code, 0) << to.err;
    const RunResult back = texgrid(fmt::format("convert {} {}", p(std::string("room.") + ext), p(std::string("back_") + ext + ".ply")));
    ASSERT_EQ(back.exit_code, 0) << back.err;
    auto r = formats::read_cloud(dir_ / (std::string("back_") + ext + ".ply"));
    ASSERT_TRUE(r.ok());
    ASSERT_EQ(r->cloud.size(), cloud.size()) << ext;
    for (std::size_t i = 0; i < cloud.size(); i += 97) {
      EXPECT_LE((r->cloud.points[i] - cloud.points[i]).norm(), 1e-4f) << ext << " point " << i;
      EXPECT_EQ(r->cloud.colors[i], cloud.colors[i]) << ext << " point " << i;
    }
  }
  const auto e57 = info("room.e57");
  EXPECT_EQ(e57["format"], "e57");
  EXPECT_EQ(e57["points"], cloud.size());
  ASSERT_EQ(e57["scans"].size(), 1u);
  EXPECT_EQ(e57["scans"][0]["points"], cloud.size());
  EXPECT_EQ(e57["scans"][0]["has_color"], true);
  EXPECT_EQ(e57["images"].size(), 0u);
  const auto las = info("room.las");
  EXPECT_EQ(las["las"]["version"], "1.4");
  EXPECT_EQ(las["las"]["point_format"], 7);
  EXPECT_EQ(las["las"]["points"], cloud.size());
  const RunResult text = texgrid("info " + p("room.e57"));
  EXPECT_THAT(text.out, HasSubstr("scan 0:"));
}

TEST_F(CliScannerTest, GeoreferencedLasKeepsItsOffsetThroughPly) {
  formats::ColorCloud cloud = room();
  cloud.origin = Eigen::Vector3d(630000, 4830000, 120);
  ASSERT_TRUE(formats::write_las(dir_ / "site.las", cloud).ok());
  const auto j = info("site.las");
  EXPECT_EQ(j["origin"], nlohmann::json({630000.0, 4830000.0, 120.0}));
  EXPECT_NEAR(j["bounds"]["min"][0].get<double>(), 630000.0, 1e-3);
  EXPECT_NEAR(j["bounds"]["max"][1].get<double>(), 4830003.0, 1e-3);
  ASSERT_EQ(texgrid("convert " + p("site.las") + " " + p("site.ply")).exit_code, 0);
  ASSERT_EQ(texgrid("convert " + p("site.ply") + " " + p("again.las") + " --crop 630001,4830000,119,630002,4830003,121").exit_code, 0);
  auto again = formats::read_las_info(dir_ / "again.las");
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->offset, cloud.origin);
  EXPECT_GE(again->min.x(), 630001.0);
  EXPECT_LE(again->max.x(), 630002.0);
  EXPECT_GT(again->points, 1000u);
  const RunResult pcd = texgrid("convert " + p("site.las") + " " + p("site.pcd"));
  EXPECT_EQ(pcd.exit_code, 0);
  EXPECT_THAT(pcd.err, HasSubstr("cannot record the local origin"));
}

TEST_F(CliScannerTest, LazAndBrokenFilesExitTwo) {
  ASSERT_TRUE(formats::write_las(dir_ / "a.las", room()).ok());
  std::string bytes = testing::read_text(dir_ / "a.las");
  bytes[104] = static_cast<char>(bytes[104] | 0x80);  // the LASzip flag on the point format
  testing::write_text(dir_ / "a.laz", bytes);
  const RunResult laz = texgrid("info " + p("a.laz"));
  EXPECT_EQ(laz.exit_code, 2);
  EXPECT_THAT(laz.err, HasSubstr("LAZ"));
  EXPECT_THAT(laz.err, HasSubstr("laszip"));
  const RunResult write_laz = texgrid("convert " + p("a.las") + " " + p("b.laz"));
  EXPECT_EQ(write_laz.exit_code, 2);
  EXPECT_THAT(write_laz.err, HasSubstr("cannot write LAZ"));
  ASSERT_EQ(texgrid("convert " + p("a.las") + " " + p("a.e57")).exit_code, 0);
  std::string e57 = testing::read_text(dir_ / "a.e57");
  e57[2000] ^= 1;
  testing::write_text(dir_ / "bad.e57", e57);
  const RunResult bad = texgrid("info " + p("bad.e57"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("bad.e57"));
  EXPECT_THAT(bad.err, HasSubstr("byte offset 1024"));
}

TEST_F(CliScannerTest, IngestE57ThenBuild) {
  const formats::ColorCloud a = room();
  formats::ColorCloud b = room();
  b.origin = Eigen::Vector3d(0.5, 0, 0);
  formats::Pose3 Tb = formats::Pose3::Identity();
  Tb.linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Tb.translation() = Eigen::Vector3d(600000.2, 5000000.3, 10.0);  // a georeferenced station
  formats::Pose3 Ta = Tb;
  Ta.translation().x() += 1.0;
  ASSERT_TRUE(formats::write_e57(dir_ / "site.e57", {{"Station 1", &a, Ta}, {"Station 2", &b, Tb}}).ok());
  const auto j = info("site.e57");
  ASSERT_EQ(j["scans"].size(), 2u);
  EXPECT_EQ(j["scans"][0]["name"], "Station 1");
  EXPECT_NEAR(j["scans"][1]["pose"]["translation"][0].get<double>(), (Tb * Eigen::Vector3d(0.5, 0, 0)).x(), 1e-6);  // b's origin folded in
  ASSERT_EQ(texgrid("convert " + p("site.e57") + " " + p("copy.e57")).exit_code, 0);  // scan by scan, poses kept
  const auto copy = info("copy.e57");
  ASSERT_EQ(copy["scans"].size(), 2u);
  for (const char* part : {"translation", "rotation"})
    for (std::size_t k = 0; k < copy["scans"][1]["pose"][part].size(); ++k)
      EXPECT_NEAR(copy["scans"][1]["pose"][part][k].get<double>(), j["scans"][1]["pose"][part][k].get<double>(), 1e-9) << part;
  EXPECT_EQ(copy["scans"][0]["points"], a.size());
  const RunResult ingest = texgrid("ingest e57 " + p("site.e57") + " -o " + p("out/scans.yaml"));
  ASSERT_EQ(ingest.exit_code, 0) << ingest.err;
  auto set = formats::read_scan_set(dir_ / "out/scans.yaml");
  ASSERT_TRUE(set.ok()) << set.error().message;
  ASSERT_EQ(set->scans.size(), 2u);
  EXPECT_EQ(set->scans[0].id, "Station_1");
  EXPECT_EQ(set->origin, Eigen::Vector3d(600000, 5000000, 0));
  EXPECT_LT((set->scans[0].T_world_scanner.translation() - Eigen::Vector3d(1.2, 0.3, 10.0)).norm(), 1e-9);
  EXPECT_TRUE(set->scans[1].T_world_scanner.linear().isApprox(Tb.linear()));
  // the same world point from both files: scan b's first point
  auto cloud_b = formats::read_cloud(set->resolve(set->scans[1]));
  ASSERT_TRUE(cloud_b.ok());
  const Eigen::Vector3d world = set->origin + set->scans[1].T_world_scanner * cloud_b->cloud.points[0].cast<double>();
  EXPECT_LT((world - Tb * (b.origin + b.points[0].cast<double>())).norm(), 1e-6);
  const RunResult build = texgrid("build " + p("out/scans.yaml") + " -o " + p("map") + " --resolution 0.1");
  EXPECT_EQ(build.exit_code, 0) << build.err;
  EXPECT_TRUE(fs::exists(dir_ / "map/map.yaml"));
}

TEST_F(CliScannerTest, ScansYamlNamesOneScanOfAnE57) {
  const formats::ColorCloud a = room();
  formats::Pose3 T = formats::Pose3::Identity();
  T.translation() = Eigen::Vector3d(2, 1, 0);
  ASSERT_TRUE(formats::write_e57(dir_ / "site.e57", {{"a", &a}, {"b", &a, T}}).ok());
  testing::write_text(dir_ / "scans.yaml", "scans:\n  - {id: b, file: site.e57, scan: 1}\n");
  const RunResult build = texgrid("build " + p("scans.yaml") + " -o " + p("map") + " --resolution 0.1");
  EXPECT_EQ(build.exit_code, 0) << build.err;
  const auto map = testing::read_text(dir_ / "map/map.yaml");
  EXPECT_THAT(map, HasSubstr("site.e57"));
  testing::write_text(dir_ / "bad.yaml", "scans:\n  - {id: b, file: site.e57, scan: 5}\n");
  const RunResult bad = texgrid("build " + p("bad.yaml") + " -o " + p("map2"));
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("scan 5 does not exist"));
}

TEST_F(CliScannerTest, IngestPtx) {
  testing::write_text(dir_ / "two.ptx",
                      "1\n2\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 1 0 0\n-1 0 0 0\n0 0 1 0\n10 20 30 1\n"
                      "1 0 0 0.5\n0 0 0 0.5\n"
                      "2\n1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n5 5 5 0.1\n6 6 6 0.2\n");
  const RunResult ingest = texgrid("ingest ptx " + p("two.ptx") + " -o " + p("scans.yaml"));
  ASSERT_EQ(ingest.exit_code, 0) << ingest.err;
  auto set = formats::read_scan_set(dir_ / "scans.yaml");
  ASSERT_TRUE(set.ok()) << set.error().message;
  ASSERT_EQ(set->scans.size(), 2u);
  EXPECT_TRUE(set->scans[0].T_world_scanner.translation().isApprox(Eigen::Vector3d(10, 20, 30)));
  EXPECT_TRUE((set->scans[0].T_world_scanner.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY()));
  auto first = formats::read_cloud(set->resolve(set->scans[0]));
  ASSERT_TRUE(first.ok());
  EXPECT_EQ(first->cloud.size(), 1u);  // the cell without return is dropped
  const auto j = info("two.ptx");
  ASSERT_EQ(j["scans"].size(), 2u);
  EXPECT_EQ(j["scans"][0]["no_return"], 1);
  EXPECT_EQ(j["points"], 3);
  const RunResult bad = texgrid("ingest ptx " + p("missing.ptx") + " -o " + p("x.yaml"));
  EXPECT_EQ(bad.exit_code, 2);
}

TEST_F(CliScannerTest, InfoListsTheImagesOfASharedE57) {
  const fs::path file = texgrid::testing::real_data("scanner_formats/e57/tiny_pc_and_images.e57");
  if (!fs::exists(file)) GTEST_SKIP() << "no shared data";
  const RunResult r = texgrid("info --json '" + file.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["images"].size(), 4u);
  EXPECT_EQ(j["images"][2]["representation"], "pinhole");
  EXPECT_EQ(j["images"][2]["width"], 100);
  EXPECT_EQ(j["images"][1]["has_pose"], true);
  const RunResult text = texgrid("info '" + file.string() + "'");
  EXPECT_THAT(text.out, HasSubstr("image 3:"));
  EXPECT_THAT(text.out, HasSubstr("cylindrical"));
}

}  // namespace
}  // namespace texgrid
