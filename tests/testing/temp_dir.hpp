#pragma once
// A fresh folder under the system temp folder, removed with all it holds when the TempDir goes out
// of scope (a failed assertion included), so that tests leave nothing behind in /tmp.
#include <unistd.h>

#include <filesystem>
#include <random>
#include <string>
#include <utility>

namespace texgrid::testing {

class TempDir {
 public:
  /// /tmp/texgrid_NAME_PID_RANDOM, created empty.
  explicit TempDir(const std::string& name = "test") {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() /
            ("texgrid_" + name + "_" + std::to_string(::getpid()) + "_" + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    if (!path_.empty()) std::filesystem::remove_all(path_, ec);
  }
  TempDir(TempDir&& other) noexcept : path_(std::exchange(other.path_, {})) {}
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  TempDir& operator=(TempDir&&) = delete;

  const std::filesystem::path& path() const { return path_; }
  operator const std::filesystem::path&() const { return path_; }  // NOLINT(google-explicit-constructor)
  std::filesystem::path operator/(const std::filesystem::path& name) const { return path_ / name; }
  std::string string() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace texgrid::testing
