// cli/output_guard: an output is refused exactly when writing it would replace one of the inputs,
// however the two paths are spelled ("no lost data").
#include "cli/output_guard.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/poses_fixtures.hpp"

namespace texgrid::cli {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class OutputGuardTest : public ::testing::Test {
 protected:
  OutputGuardTest() {
    testing::write_text(dir_ / "in.ply", "ply\n");
    testing::write_text(dir_ / "log" / "log.clf", "ODOM 0 0 0 0 0 0 0 h 0\n");
    testing::write_text(dir_ / "log" / "images" / "frame_0000.png", "png");
  }
  fs::path in() const { return dir_ / "in.ply"; }
  Status file(const fs::path& out) const {
    const fs::path inputs[] = {in()};
    return refuse_overwriting_inputs(out, inputs);
  }
  Status folder(const fs::path& out, std::vector<std::string> written) const {
    const fs::path inputs[] = {dir_ / "log" / "log.clf", dir_ / "log" / "images" / "frame_0000.png"};
    return refuse_overwriting_inputs_in(out, written, inputs);
  }
  testing::TempDir dir_;
};

TEST_F(OutputGuardTest, OutputThatIsTheInputIsAUsageErrorNamingBoth) {
  const Status st = file(in());
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, ErrorCode::kBadInput);
  EXPECT_THAT(st.error().message, HasSubstr("-o " + in().string() + " would overwrite the input " + in().string()));
  const fs::path inputs[] = {in()};
  EXPECT_THAT(refuse_overwriting_inputs(in(), inputs, "--errors").error().message, HasSubstr("--errors "));
}

TEST_F(OutputGuardTest, OtherAndNonexistentOutputsAreFine) {
  EXPECT_TRUE(file(dir_ / "out.ply").ok());
  EXPECT_TRUE(file(dir_ / "missing" / "in.ply").ok());
  testing::write_text(dir_ / "other.ply", "ply\n");  // same bytes, another file
  EXPECT_TRUE(file(dir_ / "other.ply").ok());
  EXPECT_TRUE(file("").ok());  // option not given
  const fs::path missing_input[] = {dir_ / "nothing.ply"};
  EXPECT_TRUE(refuse_overwriting_inputs(dir_ / "nothing.ply", missing_input).ok());
}

TEST_F(OutputGuardTest, SpellingsOfTheSameFileAreRefused) {
  fs::create_directories(dir_ / "sub");
  EXPECT_FALSE(file(dir_.path() / "." / "in.ply").ok());
  EXPECT_FALSE(file(dir_.path() / "sub" / ".." / "in.ply").ok());
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_.path());
  const fs::path relative_inputs[] = {"in.ply"};
  const bool dot_slash = refuse_overwriting_inputs("./in.ply", relative_inputs).ok();
  const bool absolute = refuse_overwriting_inputs(in(), relative_inputs).ok();
  fs::current_path(cwd);
  EXPECT_FALSE(dot_slash);
  EXPECT_FALSE(absolute);
}

TEST_F(OutputGuardTest, SymlinksAndHardLinksToTheInputAreRefused) {
  fs::create_symlink(in(), dir_ / "link.ply");
  EXPECT_FALSE(file(dir_ / "link.ply").ok());
  fs::create_directory_symlink(dir_.path(), dir_ / "dirlink");
  EXPECT_FALSE(file(dir_ / "dirlink" / "in.ply").ok());
  fs::create_hard_link(in(), dir_ / "hard.ply");
  EXPECT_FALSE(file(dir_ / "hard.ply").ok());
  fs::create_symlink(dir_ / "gone.ply", dir_ / "dangling.ply");
  EXPECT_TRUE(file(dir_ / "dangling.ply").ok());
}

TEST_F(OutputGuardTest, FolderOutputRefusedOnlyWhereAWrittenNameIsAnInput) {
  const fs::path log = dir_ / "log";
  EXPECT_TRUE(folder(log, {"trajectory_best.tum", "plots/particles_*.png"}).ok());  // beside the inputs
  const Status st = folder(log, {"summary.json", "log.clf"});
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, ErrorCode::kBadInput);
  EXPECT_THAT(st.error().message,
              HasSubstr("-o " + log.string() + " would overwrite the input " + (log / "log.clf").string()));
  EXPECT_FALSE(folder(log, {"images/frame_*.png"}).ok());
  EXPECT_TRUE(folder(log, {"images/compare_*.png"}).ok());
  EXPECT_FALSE(folder(dir_.path() / "." / "log" / "images" / "..", {"images/frame_0000.png"}).ok());
  EXPECT_TRUE(folder(dir_ / "new", {"log.clf"}).ok());  // a folder that does not exist yet
}

TEST_F(OutputGuardTest, FolderOutputThatIsAnInputFileIsRefused) {
  EXPECT_FALSE(folder(dir_ / "log" / "log.clf", {"floor.yaml"}).ok());
}

TEST_F(OutputGuardTest, ReplacedSubfoldersRefuseEveryInputInside) {
  EXPECT_FALSE(folder(dir_.path(), {"log/"}).ok());
  EXPECT_FALSE(folder(dir_.path(), {"log/images/"}).ok());
  EXPECT_TRUE(folder(dir_.path(), {"build/", ".build.partial/"}).ok());
  const fs::path folder_input[] = {dir_ / "log" / "images"};  // an input folder inside a replaced one
  const std::string written[] = {"log/"};
  EXPECT_FALSE(refuse_overwriting_inputs_in(dir_.path(), written, folder_input).ok());
  EXPECT_TRUE(refuse_overwriting_inputs_in(dir_ / "log" / "images", written, folder_input).ok());
}

TEST_F(OutputGuardTest, ListsTheFilesEachReaderReads) {
  testing::write_text(dir_ / "map" / "floor.yaml", "image: floor_grid.pgm\nresolution: 0.05\n");
  EXPECT_THAT(floor_map_files(dir_ / "map"),
              ::testing::ElementsAre(dir_ / "map" / "floor.yaml", dir_ / "map" / "floor_grid.pgm"));
  EXPECT_THAT(floor_map_files(dir_ / "none.yaml"), ::testing::ElementsAre(dir_ / "none.yaml"));
  EXPECT_THAT(map_dir_files(dir_ / "map"), ::testing::Contains(dir_ / "map" / "map.yaml"));
}

}  // namespace
}  // namespace texgrid::cli
