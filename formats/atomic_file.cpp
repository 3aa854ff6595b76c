#include "formats/atomic_file.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

namespace texgrid::formats {
namespace fs = std::filesystem;

namespace {

fs::path temp_path_for(const fs::path& path) {
  static std::atomic<unsigned> counter{0};
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  return dir / fmt::format(".{}.tmp{}-{}{}", path.stem().string(), ::getpid(), counter++,
                           path.extension().string());
}

Status check_destination(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) return BadInput(fmt::format("{}: is a directory, cannot write a file there", path.string()));
  const fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) return BadInput(fmt::format("{}: folder {} does not exist", path.string(), dir.string()));
  return {};
}

Status rename_into_place(const fs::path& temp, const fs::path& path) {
  std::error_code ec;
  fs::rename(temp, path, ec);
  if (ec) {
    fs::remove(temp, ec);
    return BadInput(fmt::format("{}: cannot move the written file into place: {}", path.string(), ec.message()));
  }
  return {};
}

}  // namespace

Status write_file_atomic(const fs::path& path, const std::function<Status(std::ostream&)>& writer) {
  if (auto st = check_destination(path); !st) return st;
  const fs::path temp = temp_path_for(path);
  std::error_code ec;
  {
    std::ofstream out(temp, std::ios::binary | std::ios::trunc);
    if (!out) return BadInput(fmt::format("{}: cannot write: {}", path.string(), std::strerror(errno)));
    Status st = writer(out);
    out.flush();
    // A failed stream is the real cause whatever the writer said: name the file and the errno.
    if (!out) st = BadInput(fmt::format("{}: write failed: {}", path.string(), std::strerror(errno)));
    out.close();
    if (st && out.fail()) st = BadInput(fmt::format("{}: write failed on close: {}", path.string(), std::strerror(errno)));
    if (!st) {
      fs::remove(temp, ec);
      return st;
    }
  }
  return rename_into_place(temp, path);
}

Status write_path_atomic(const fs::path& path, const std::function<Status(const fs::path&)>& writer) {
  if (auto st = check_destination(path); !st) return st;
  const fs::path temp = temp_path_for(path);
  std::error_code ec;
  Status st;
  try {
    st = writer(temp);
  } catch (const std::exception& e) {
    st = BadInput(fmt::format("{}: write failed: {}", path.string(), e.what()));
  }
  if (st && !fs::is_regular_file(temp, ec)) st = BadInput(fmt::format("{}: the writer produced no file", path.string()));
  if (!st) {
    fs::remove(temp, ec);
    return st;
  }
  return rename_into_place(temp, path);
}

}  // namespace texgrid::formats
