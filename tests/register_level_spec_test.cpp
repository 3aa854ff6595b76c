// The pipeline key `register: {level: auto}` plans `register --level`; a bad value names the line.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>

#include "cli/runner/pipeline_spec.hpp"
#include "cli/runner/stage_plan.hpp"
#include "testing/temp_dir.hpp"

namespace texgrid {
namespace {
using testing::TempDir;

std::vector<std::string> register_args(const std::string& register_block, const TempDir& dir) {
  std::ofstream(dir / "p.yaml") << "name: x\ninputs: {scans: s.yaml}\nregister: " << register_block << "\n";
  auto spec = pipeline::read_pipeline_spec(dir / "p.yaml");
  EXPECT_TRUE(spec.ok()) << spec.error().message;
  if (!spec.ok()) return {};
  const auto stages = pipeline::plan_pipeline(*spec, dir / "w");
  const auto reg = std::find_if(stages.begin(), stages.end(), [](const auto& s) { return s.kind == "register"; });
  EXPECT_NE(reg, stages.end());
  return reg == stages.end() ? std::vector<std::string>{} : reg->commands.front().args;
}

TEST(PipelineSpec, LevelAutoPlansRegisterLevel) {
  const TempDir dir("register_level_spec");
  const auto on = register_args("{method: gicp, level: auto}", dir);
  EXPECT_NE(std::find(on.begin(), on.end(), "--level"), on.end());
  const auto off = register_args("{method: gicp}", dir);
  EXPECT_EQ(std::find(off.begin(), off.end(), "--level"), off.end());
  std::ofstream(dir / "bad.yaml") << "name: x\ninputs: {scans: s.yaml}\nregister:\n  level: sideways\n";
  auto bad = pipeline::read_pipeline_spec(dir / "bad.yaml");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("line 4"), std::string::npos) << bad.error().message;
  EXPECT_NE(bad.error().message.find("sideways"), std::string::npos) << bad.error().message;
}

}  // namespace
}  // namespace texgrid
