#pragma once
// A work folder's lock: one `texgrid run` at a time per folder. An fcntl write lock (an
// open-file-description lock on Linux) on WORKDIR/.texgrid.lock, which holds "host pid start-time"
// of its holder. The kernel (or, on NFS, the lock manager) drops the lock when the holding process
// ends, crash or kill included, so a lock file left behind by a dead run never blocks the next one.
#include <filesystem>
#include <string>

#include "formats/status.hpp"

namespace texgrid::pipeline {

inline constexpr const char* kWorkFolderLockFile = ".texgrid.lock";

class WorkFolderLock {
 public:
  WorkFolderLock() = default;
  WorkFolderLock(WorkFolderLock&& other) noexcept;
  WorkFolderLock& operator=(WorkFolderLock&& other) noexcept;
  WorkFolderLock(const WorkFolderLock&) = delete;
  WorkFolderLock& operator=(const WorkFolderLock&) = delete;
  ~WorkFolderLock();  ///< releases the lock (the file stays; it holds nothing once unlocked)

  bool held() const { return fd_ >= 0; }

 private:
  friend Result<WorkFolderLock> lock_work_folder(const std::filesystem::path& workdir);
  explicit WorkFolderLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

/// Creates `workdir` if missing and locks it for this process. kBadInput when another process
/// holds the lock, naming the folder and the holder's host, process id and start time.
Result<WorkFolderLock> lock_work_folder(const std::filesystem::path& workdir);

/// "host pid start-time" as this process writes it into the lock file.
std::string lock_holder_line();

}  // namespace texgrid::pipeline
