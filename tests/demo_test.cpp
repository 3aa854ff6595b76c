// `texgrid demo` on its real-data pipeline (PCL's two room scans, sample_data/real/): registered
// from the tutorial's rough guess, mapped and meshed into the report beside the simulated pipelines.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <string>

#include "testing/temp_dir.hpp"
#include "testing/texgrid_cli.hpp"

namespace fs = std::filesystem;
using texgrid::testing::slurp;
using texgrid::testing::TempDir;

namespace {

TEST(Demo, MapsTheRealRoomScansIntoTheReport) {
  const TempDir dir("demo_room");
  const fs::path out = dir / "demo";
  ASSERT_EQ(texgrid::testing::run_texgrid("demo --pipelines room -o " + out.string() + " --quiet", dir / "out.txt",
                                          dir / "err.txt"),
            0)
      << slurp(dir / "err.txt");
  const YAML::Node reg = YAML::LoadFile((out / "room" / "register" / "scans.yaml").string())["registration"];
  ASSERT_TRUE(reg && reg["scans"]);
  bool second = false;
  for (const auto& s : reg["scans"]) {
    if (s["id"].as<std::string>() != "room_scan2") continue;
    second = true;
    EXPECT_GT(s["fitness"].as<double>(), 0.6) << "the second station fits the first";
    EXPECT_LT(s["moved_m"].as<double>(), 1.0) << "the tutorial's guess is close: the result stays near it";
    EXPECT_FALSE(s["suspect"].as<bool>(false));
  }
  EXPECT_TRUE(second);
  for (const char* file : {"floor-openvdb/floor.yaml", "floor-openvdb/floor_color.png", "mesh-openvdb/map_blocks.glb"})
    EXPECT_TRUE(fs::is_regular_file(out / "room" / file)) << file;
  const std::string html = slurp(out / "report.html");
  EXPECT_NE(html.find("<h2>room</h2>"), std::string::npos);
  EXPECT_NE(html.find("<h3>Registration (gicp)</h3>"), std::string::npos);
  EXPECT_NE(html.find("src=\"room/floor-openvdb/floor_color.png\""), std::string::npos);
}

TEST(Demo, RefusesAnUnknownPreset) {
  const TempDir dir("demo_preset");
  EXPECT_EQ(texgrid::testing::run_texgrid("demo --pipelines room --preset tiny -o " + (dir / "demo").string(),
                                          dir / "out.txt", dir / "err.txt"),
            1);
  EXPECT_FALSE(fs::exists(dir / "demo" / "report.html"));
}

}  // namespace
