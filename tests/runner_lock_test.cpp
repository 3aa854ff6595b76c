// The work-folder lock: a second `texgrid run` on a folder in use exits 2 naming the holder's host
// and process; a lock file left by a dead process does not block; the lock dies with its holder.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "cli/runner/work_folder_lock.hpp"
#include "testing/lab_pipeline.hpp"
#include "testing/temp_dir.hpp"
#include "testing/texgrid_cli.hpp"

namespace fs = std::filesystem;
using texgrid::testing::slurp;
using texgrid::testing::TempDir;

namespace texgrid::pipeline {
namespace {

std::string host_name() {
  char name[256] = {};
  ::gethostname(name, sizeof name - 1);
  return name;
}

/// Exit code of a child process that tries to lock `work` (0: got it, 2: refused); its error on `err`.
int lock_in_child(const fs::path& work, const fs::path& err) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    auto lock = lock_work_folder(work);
    if (!lock) std::ofstream(err) << lock.error().message;
    ::_exit(lock ? 0 : 2);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(WorkFolderLock, HeldLockRefusesOthersAndNamesTheHolder) {
  const TempDir dir("lock_held");
  const fs::path work = dir / "work";
  {
    auto lock = lock_work_folder(work);
    ASSERT_TRUE(lock.ok()) << lock.error().message;
    EXPECT_EQ(slurp(work / kWorkFolderLockFile), lock_holder_line() + "\n");
    EXPECT_EQ(lock_in_child(work, dir / "err.txt"), 2);
    const std::string message = slurp(dir / "err.txt");
    EXPECT_NE(message.find("in use"), std::string::npos) << message;
    EXPECT_NE(message.find("host " + host_name()), std::string::npos) << message;
    EXPECT_NE(message.find("process " + std::to_string(::getpid())), std::string::npos) << message;
  }
  EXPECT_EQ(lock_in_child(work, dir / "err2.txt"), 0) << "released when its holder lets go";
}

TEST(WorkFolderLock, StaleLockFileOfADeadProcessDoesNotBlock) {
  const TempDir dir("lock_stale");
  const fs::path work = dir / "work";
  fs::create_directories(work);
  // A run that took the lock and was killed: the file remains, the lock does not.
  const pid_t pid = ::fork();
  if (pid == 0) {
    auto lock = lock_work_folder(work);
    ::kill(::getpid(), SIGKILL);
    ::_exit(lock ? 0 : 1);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  const std::string stale = slurp(work / kWorkFolderLockFile);
  ASSERT_NE(stale.find(" " + std::to_string(pid) + " "), std::string::npos) << stale;
  auto lock = lock_work_folder(work);
  ASSERT_TRUE(lock.ok()) << lock.error().message;
  EXPECT_EQ(slurp(work / kWorkFolderLockFile), lock_holder_line() + "\n") << "the new holder's line replaces the old";
}


// Two `texgrid run`s on one folder: the second, started while the first holds the lock, exits 2
// naming the first's host and process; once the first is killed, a third run completes.
TEST(WorkFolderLock, SecondRunOnAFolderInUseExits2NamingTheHolder) {
  const TempDir dir("lock_runs");
  const fs::path pipeline = texgrid::testing::write_lab_pipeline(dir, "lock"), work = dir / "work";
  const pid_t first = ::fork();
  ASSERT_GE(first, 0);
  if (first == 0) {
    ::freopen("/dev/null", "w", stderr);
    ::freopen("/dev/null", "w", stdout);
    ::execl(TEXGRID_BINARY, TEXGRID_BINARY, "run", pipeline.c_str(), "-o", work.c_str(), "--quiet", nullptr);
    ::_exit(127);
  }
  const std::string holder_pid = " " + std::to_string(first) + " ";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (std::chrono::steady_clock::now() < deadline &&
         slurp(work / kWorkFolderLockFile).find(holder_pid) == std::string::npos)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ASSERT_NE(slurp(work / kWorkFolderLockFile).find(holder_pid), std::string::npos) << "the first run took the lock";
  const int second = testing::run_texgrid("run " + pipeline.string() + " -o " + work.string() + " --quiet",
                                          dir / "out.txt", dir / "err.txt");
  const bool first_still_running = ::waitpid(first, nullptr, WNOHANG) == 0;
  ::kill(first, SIGKILL);
  int status = 0;
  ::waitpid(first, &status, 0);
  if (!first_still_running) GTEST_SKIP() << "the first run ended before the second started: nothing to compare";
  EXPECT_EQ(second, 2);
  const std::string err = slurp(dir / "err.txt");
  EXPECT_NE(err.find("work folder in use"), std::string::npos) << err;
  EXPECT_NE(err.find("host " + host_name() + ", process " + std::to_string(first)), std::string::npos) << err;

  // The killed run's lock file remains; it does not block.
  ASSERT_TRUE(fs::exists(work / kWorkFolderLockFile));
  EXPECT_EQ(testing::run_texgrid("run " + pipeline.string() + " -o " + work.string() + " --quiet", dir / "out3.txt",
                                 dir / "err3.txt"),
            0)
      << slurp(dir / "err3.txt");
}

// `texgrid demo` takes the same locks: its output folder, then each pipeline's work folder.
TEST(WorkFolderLock, DemoRefusesFoldersInUse) {
  testing::TempDir dir("lock_demo");
  for (const fs::path& held : {dir / "demo", dir / "demo2" / "lab"}) {
    auto lock = lock_work_folder(held);
    ASSERT_TRUE(lock.ok()) << lock.error().message;
    const fs::path out = held.filename() == "lab" ? held.parent_path() : held;
    EXPECT_EQ(testing::run_texgrid("demo -o " + out.string() + " --quiet", dir / "out.txt", dir / "err.txt"), 2);
    const std::string err = slurp(dir / "err.txt");
    EXPECT_NE(err.find("work folder in use"), std::string::npos) << err;
    EXPECT_NE(err.find("process " + std::to_string(::getpid())), std::string::npos) << err;
  }
}

}  // namespace
}  // namespace texgrid::pipeline
