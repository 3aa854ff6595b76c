#include "cli/runner/work_folder_lock.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <utility>

#include <fmt/format.h>

namespace texgrid::pipeline {
namespace fs = std::filesystem;
namespace {

std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown-host";
  return name;
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char text[32] = {};
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

/// The whole file from its start (a few dozen bytes).
std::string read_all(int fd) {
  std::string text;
  char buf[256];
  off_t at = 0;
  for (ssize_t n; (n = ::pread(fd, buf, sizeof buf, at)) > 0; at += n) text.append(buf, static_cast<std::size_t>(n));
  while (!text.empty() && (text.back() == '\n' || text.back() == '\0')) text.pop_back();
  return text;
}

// Open-file-description locks where the system has them (Linux): unlike classic fcntl locks they
// are not dropped when this process closes some other descriptor of the same file. Both kinds go
// to the server on NFS.
#ifdef F_OFD_SETLK
constexpr int kSetLock = F_OFD_SETLK;
#else
constexpr int kSetLock = F_SETLK;
#endif

struct flock whole_file(short type) {
  struct flock lock{};  // l_pid 0, as open-file-description locks require
  lock.l_type = type;
  lock.l_whence = SEEK_SET;
  lock.l_start = 0;
  lock.l_len = 0;  // to the end, however long
  return lock;
}

}  // namespace

std::string lock_holder_line() {
  static const std::string started = utc_now();  // first asked: when this run took the lock
  return fmt::format("{} {} {}", host_name(), ::getpid(), started);
}

WorkFolderLock::WorkFolderLock(WorkFolderLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
WorkFolderLock& WorkFolderLock::operator=(WorkFolderLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}
WorkFolderLock::~WorkFolderLock() {
  if (fd_ >= 0) ::close(fd_);  // closing drops the fcntl lock
}

Result<WorkFolderLock> lock_work_folder(const fs::path& workdir) {
  std::error_code ec;
  fs::create_directories(workdir, ec);
  if (ec) return BadInput(fmt::format("{}: cannot create: {}", workdir.string(), ec.message()));
  const fs::path file = workdir / kWorkFolderLockFile;
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return BadInput(fmt::format("{}: cannot open: {}", file.string(), std::strerror(errno)));
  struct flock lock = whole_file(F_WRLCK);
  if (::fcntl(fd, kSetLock, &lock) != 0) {
    const int err = errno;
    std::string holder = read_all(fd);
    ::close(fd);
    if (err != EACCES && err != EAGAIN)
      return BadInput(fmt::format("{}: cannot lock: {}", file.string(), std::strerror(err)));
    if (holder.empty())
      return BadInput(fmt::format("{}: work folder in use by another texgrid run (it has not written its host and "
                                  "process into {} yet)", workdir.string(), file.string()));
    // Words of the holder line: host pid start-time.
    std::string host = holder, pid, start;
    if (const auto a = holder.find(' '); a != std::string::npos) {
      host = holder.substr(0, a);
      const auto b = holder.find(' ', a + 1);
      pid = holder.substr(a + 1, b == std::string::npos ? std::string::npos : b - a - 1);
      if (b != std::string::npos) start = holder.substr(b + 1);
    }
    if (pid.empty())
      return BadInput(fmt::format("{}: work folder in use by another texgrid run: {}", workdir.string(), holder));
    return BadInput(fmt::format("{}: work folder in use by another texgrid run: host {}, process {}{} ({})",
                                workdir.string(), host, pid, start.empty() ? "" : ", started " + start,
                                file.string()));
  }
  const std::string line = lock_holder_line() + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, line.data(), line.size(), 0) != static_cast<ssize_t>(line.size())) {
    const int err = errno;
    ::close(fd);
    return BadInput(fmt::format("{}: cannot write: {}", file.string(), std::strerror(err)));
  }
  return WorkFolderLock(fd);
}

}  // namespace texgrid::pipeline
