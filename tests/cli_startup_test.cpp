// The `texgrid` front program: --help, --version and info run in it without loading PCL, VTK,
// OpenVDB, Embree, TBB or OpenCV's image codecs; every other subcommand runs from its own program
// in libexec/texgrid/ with the same help, and a missing one is reported, not a crash. Programs that
// read or write no images (convert, build, mesh, register, run) load no image codecs either, nor
// does `ingest` of point clouds (its image modes run from texgrid-ingest-images).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "testing/temp_dir.hpp"
#include "testing/texgrid_cli.hpp"

namespace texgrid {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

/// Runs `env BINARY ARGS` with stdout and stderr captured in `dir`.
RunResult run(const fs::path& dir, const std::string& binary, const std::string& args, const std::string& env = "") {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = env + " '" + binary + "' " + args + " > '" + out.string() + "' 2> '" + err.string() + "'";
  const int code = testing::run_shell(cmd);
  return {code, testing::slurp(out), testing::slurp(err)};
}

/// The shared objects ld.so maps for `texgrid ARGS` (its LD_DEBUG=files trace), one per line.
std::string loaded_objects(const fs::path& dir, const std::string& args) {
  const fs::path trace = dir / "ld";
  run(dir, TEXGRID_BINARY, args, "LD_DEBUG=files LD_DEBUG_OUTPUT='" + trace.string() + "'");
  std::string objects;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().filename().string().rfind("ld.", 0) != 0) continue;
    std::ifstream in(entry.path());
    for (std::string line; std::getline(in, line);)
      if (line.find("generating link map") != std::string::npos) objects += line + "\n";
  }
  return objects;
}

void expect_light(const std::string& objects) {
  EXPECT_THAT(objects, HasSubstr("libc.so"));  // the trace itself worked
  for (const char* heavy : {"libpcl", "libvtk", "libopenvdb", "libembree", "libtbb", "libopencv_imgcodecs", "libgdal",
                            "libmpi", "libQt", "texgrid_grid", "texgrid_register"})
    EXPECT_THAT(objects, Not(HasSubstr(heavy)));
}

TEST(CliStartup, HelpVersionAndInfoLoadNoHeavyLibrary) {
  testing::TempDir dir("startup");
  expect_light(loaded_objects(dir.path(), "--help"));
  expect_light(loaded_objects(dir.path(), "--version"));
  std::ofstream(dir.path() / "a.ply") << "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                         "property float z\nend_header\n0 0 0\n1 2 3\n";
  expect_light(loaded_objects(dir.path(), "info '" + (dir.path() / "a.ply").string() + "'"));
  const RunResult info = run(dir.path(), TEXGRID_BINARY, "info --json '" + (dir.path() / "a.ply").string() + "'");
  EXPECT_EQ(info.exit_code, 0) << info.err;
  EXPECT_THAT(info.out, HasSubstr("\"points\":2"));
}

TEST(CliStartup, ProgramsWithoutImagesLoadNoImageCodecs) {
  testing::TempDir dir("startup");
  const fs::path ply = dir.path() / "a.ply";
  std::ofstream(ply) << "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                        "property float z\nend_header\n0 0 0\n1 2 3\n";
  const auto objects_of = [&](const std::string& name, const std::string& args) {
    const fs::path sub = dir.path() / name;  // one trace folder per command: traces are not mixed
    fs::create_directories(sub);
    return loaded_objects(sub, args);
  };
  const std::string convert = objects_of("convert", "-q convert '" + ply.string() + "' '" + (dir.path() / "a.pcd").string() + "'");
  EXPECT_TRUE(fs::exists(dir.path() / "a.pcd"));
  // convert: the formats library alone (no grid, no PCL, no TBB)
  for (const char* heavy : {"libopencv", "libgdal", "libvtk", "libQt", "libmpi", "libpcl", "libopenvdb", "libtbb", "texgrid_grid"})
    EXPECT_THAT(convert, Not(HasSubstr(heavy))) << "convert";
  for (const char* command : {"build", "mesh", "register", "run"}) {
    const std::string objects = objects_of(command, std::string(command) + " --help");
    EXPECT_THAT(objects, HasSubstr("libtexgrid_formats"));  // the trace reached the subcommand's program
    for (const char* heavy : {"libopencv_imgcodecs", "libgdal", "libvtk", "libQt", "libmpi"})
      EXPECT_THAT(objects, Not(HasSubstr(heavy))) << command;
  }
}

TEST(CliStartup, IngestOfPointCloudsLoadsNoImageCodecsAndTheImageModesStillRun) {
  testing::TempDir dir("startup");
  fs::create_directories(dir.path() / "clouds");
  std::ofstream(dir.path() / "clouds" / "a.ply") << "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                                                    "property float y\nproperty float z\nend_header\n0 0 0\n1 2 3\n";
  const fs::path trace = dir.path() / "scans";
  fs::create_directories(trace);
  const std::string objects = loaded_objects(
      trace, "-q ingest scans '" + (dir.path() / "clouds").string() + "' -o '" + (dir.path() / "set" / "scans.yaml").string() + "'");
  EXPECT_TRUE(fs::exists(dir.path() / "set" / "scans.yaml")) << "ingest scans ran";
  EXPECT_THAT(objects, HasSubstr("libtexgrid_formats"));
  for (const char* heavy : {"libopencv", "libgdal", "libvtk", "libQt", "libmpi", "libpcl", "texgrid_register", "texgrid_rosbag"})
    EXPECT_THAT(objects, Not(HasSubstr(heavy))) << "ingest scans";
  // the image modes are handed to texgrid-ingest-images with the same argv: its errors, its exit codes
  const RunResult rgbd = run(dir.path(), TEXGRID_BINARY, "ingest rgbd '" + (dir.path() / "nope").string() + "' -o x.yaml");
  EXPECT_EQ(rgbd.exit_code, 2) << rgbd.err;
  EXPECT_THAT(rgbd.err, HasSubstr("nope"));
  const fs::path rgbd_trace = dir.path() / "rgbd";
  fs::create_directories(rgbd_trace);
  EXPECT_THAT(loaded_objects(rgbd_trace, "ingest rgbd '" + (dir.path() / "nope").string() + "' -o x.yaml"),
              HasSubstr("libopencv_imgcodecs"));
  const RunResult help = run(dir.path(), TEXGRID_BINARY, "ingest --help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* mode : {"rgbd", "e57", "ptx", "rosbag", "scans"}) EXPECT_THAT(help.out, HasSubstr(mode)) << mode;
}

TEST(CliStartup, TopLevelHelpListsEverySubcommand) {
  testing::TempDir dir("startup");
  const RunResult r = run(dir.path(), TEXGRID_BINARY, "--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* name : {"build", "calibrate-motion", "convert", "demo", "disagreement", "eval", "floor", "floorline",
                           "info", "ingest", "localize", "merge", "mesh", "plot", "register", "render", "run", "simulate"})
    EXPECT_THAT(r.out, HasSubstr(std::string("\n  ") + name + " ")) << name;
}

TEST(CliStartup, SubcommandHelpComesFromItsProgramWhereverHelpIsGiven) {
  testing::TempDir dir("startup");
  for (const char* args : {"build --help", "--help build", "-q build --help"}) {
    const RunResult r = run(dir.path(), TEXGRID_BINARY, args);
    EXPECT_EQ(r.exit_code, 0) << args;
    EXPECT_THAT(r.out, HasSubstr("build [OPTIONS] SCANS")) << args;
    EXPECT_THAT(r.out, HasSubstr("--resolution")) << args;
  }
  const RunResult bad = run(dir.path(), TEXGRID_BINARY, "build s.yaml -o out --no-such-option");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_THAT(bad.err, HasSubstr("not expected: --no-such-option"));
}

TEST(CliStartup, MissingSubcommandProgramIsReportedWithExitCode3) {
  testing::TempDir dir("startup");
  const fs::path lone = dir.path() / "bin" / "texgrid";  // a front without libexec/ beside it
  fs::create_directories(lone.parent_path());
  fs::copy_file(TEXGRID_BINARY, lone);
  const RunResult r = run(dir.path(), lone.string(), "mesh m -o x.ply");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("cannot run the mesh subcommand"));
  EXPECT_THAT(r.err, HasSubstr("libexec/texgrid/texgrid-mesh"));
  EXPECT_EQ(run(dir.path(), lone.string(), "--version").exit_code, 0);  // the front alone still answers
}

}  // namespace
}  // namespace texgrid
