#include "cli/subprocess.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>

#include "cli/subcommand_exec.hpp"

namespace texgrid::cli {
namespace fs = std::filesystem;

int run_self(const std::vector<std::string>& args, const fs::path& stdout_file, ChildUsage* usage) {
  std::error_code ec;
  const fs::path self = front_executable();
  if (self.empty()) return 127;
  const fs::path temp = stdout_file.empty() ? fs::path() : fs::path(stdout_file.string() + ".partial");
  std::vector<std::string> argv_storage;
  argv_storage.push_back(self.string());
  argv_storage.insert(argv_storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_storage) argv.push_back(a.data());
  argv.push_back(nullptr);

  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return 127;
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(126);  // the parent died before prctl took effect
    if (!temp.empty()) {
      const int fd = open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd < 0 || dup2(fd, STDOUT_FILENO) < 0) _exit(126);
      close(fd);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  struct rusage used {};
  while (wait4(pid, &status, 0, &used) < 0) {
    if (errno != EINTR) return 127;
  }
  if (usage) {
    const auto seconds = [](const timeval& t) { return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec); };
    usage->cpu_seconds = seconds(used.ru_utime) + seconds(used.ru_stime);
    usage->max_rss_mib = static_cast<double>(used.ru_maxrss) / 1024.0;  // Linux: KiB
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  if (!temp.empty()) {
    if (code == 0) fs::rename(temp, stdout_file, ec);
    else fs::remove(temp, ec);
    if (ec) return 126;
  }
  return code;
}

}  // namespace texgrid::cli
