// No lost data: artefacts are written to a temp file and renamed; a failed write is a clear error
// and leaves the old file intact, with no temp file left behind.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "formats/atomic_file.hpp"
#include "formats/cloud_io.hpp"
#include "testing/temp_dir.hpp"
#include "testing/texgrid_cli.hpp"

namespace fs = std::filesystem;
using texgrid::testing::slurp;
using texgrid::testing::TempDir;
using namespace texgrid;

namespace {


std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

Status write_text(const fs::path& p, const std::string& text) {
  return formats::write_file_atomic(p, [&](std::ostream& out) {
    out << text;
    return Status();
  });
}

formats::ColorCloud cloud_of(std::size_t n) {
  formats::ColorCloud c;
  for (std::size_t i = 0; i < n; ++i) {
    c.points.emplace_back(float(i), 0.5f * float(i), 1.0f);
    c.colors.push_back({std::uint8_t(i), 2, 3});
  }
  return c;
}

}  // namespace

TEST(AtomicFile, WritesAndReplaces) {
  const TempDir dir("atomic_replace");
  ASSERT_TRUE(write_text(dir / "a.txt", "one").ok());
  ASSERT_TRUE(write_text(dir / "a.txt", "two").ok());
  EXPECT_EQ(slurp(dir / "a.txt"), "two");
  EXPECT_EQ(entries(dir), 1u) << "no temp file may be left behind";
}

TEST(AtomicFile, WriterFailingAfterNBytesKeepsOldFile) {
  const TempDir dir("atomic_inject");
  ASSERT_TRUE(write_text(dir / "a.txt", "old content").ok());
  // An injected failure after 5 bytes, as a full disk would give mid-write.
  auto st = formats::write_file_atomic(dir / "a.txt", [](std::ostream& out) {
    out << "new c";
    out.setstate(std::ios::badbit);
    return Status();
  });
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("a.txt"), std::string::npos) << st.error().message;
  EXPECT_EQ(slurp(dir / "a.txt"), "old content");
  EXPECT_EQ(entries(dir), 1u);
  // A writer that gives up with its own error: same guarantee.
  st = formats::write_file_atomic(dir / "a.txt", [](std::ostream& out) {
    out << "partial";
    return Status(BadInput("gave up"));
  });
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(slurp(dir / "a.txt"), "old content");
  EXPECT_EQ(entries(dir), 1u);
}

TEST(AtomicFile, PathIsADirectoryOrFolderMissing) {
  const TempDir dir("atomic_dir");
  fs::create_directories(dir / "sub");
  auto st = write_text(dir / "sub", "x");
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("directory"), std::string::npos) << st.error().message;
  st = write_text(dir / "missing" / "a.txt", "x");
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().code, ErrorCode::kBadInput);
}

TEST(AtomicFile, PathWritersKeepTheExtensionAndCleanUp) {
  const TempDir dir("atomic_path");
  fs::path seen;
  ASSERT_TRUE(formats::write_path_atomic(dir / "img.png", [&](const fs::path& temp) {
                seen = temp;
                std::ofstream(temp) << "png";
                return Status();
              }).ok());
  EXPECT_EQ(seen.extension(), ".png");
  EXPECT_EQ(seen.parent_path(), dir);
  EXPECT_EQ(slurp(dir / "img.png"), "png");
  auto st = formats::write_path_atomic(dir / "img.png", [&](const fs::path& temp) -> Status {
    std::ofstream(temp) << "half";
    throw std::runtime_error("library exploded");
  });
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(slurp(dir / "img.png"), "png");
  EXPECT_EQ(entries(dir), 1u);
}

// A real full disk: a 64 KiB tmpfs (needs root and mount; skipped where that is not allowed).
TEST(AtomicFile, FullDiskIsAClearErrorAndKeepsOldFile) {
  const TempDir dir("atomic_tmpfs");
  const std::string mount = "mount -t tmpfs -o size=64k tmpfs " + dir.string() + " 2>/dev/null";
  if (::geteuid() != 0 || std::system(mount.c_str()) != 0) GTEST_SKIP() << "cannot mount a tmpfs here";
  const auto small = cloud_of(100);
  const auto st_small = formats::write_cloud(dir / "cloud.ply", small);
  const auto big_st = formats::write_cloud(dir / "cloud.ply", cloud_of(200000));  // ~3 MB, does not fit
  const auto after = formats::read_cloud(dir / "cloud.ply");
  const auto left = entries(dir);
  std::system(("umount " + dir.string()).c_str());
  ASSERT_TRUE(st_small.ok()) << st_small.error().message;
  ASSERT_FALSE(big_st.ok());
  EXPECT_NE(big_st.error().message.find("cloud.ply"), std::string::npos) << big_st.error().message;
  ASSERT_TRUE(after.ok());
  EXPECT_EQ(after->cloud.size(), 100u) << "the old file must survive a full disk";
  EXPECT_EQ(left, 1u) << "no temp file may be left on the full disk";
}
