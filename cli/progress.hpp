#pragma once
// A progress bar on stderr for long work; silent with --quiet or when stderr is not a terminal
// (then it prints a line every 10% so logs of CI runs still show movement).
#include <chrono>
#include <string>

namespace texgrid::cli {

class ProgressBar {
 public:
  ProgressBar(std::string label, bool quiet);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// fraction in [0, 1]; cheap to call often (redraws at most ~10 times a second).
  void update(double fraction);
  void finish();

 private:
  std::string label_;
  bool quiet_;
  bool tty_;
  bool finished_ = false;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace texgrid::cli
