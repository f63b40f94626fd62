// The progress line of adrcsm sweep and tune on stderr: "COMMAND [#####.....] DONE/TOTAL
// WHAT", shown once the command has run a second and redrawn in place, on a terminal only.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <string>

namespace adrcsm::run {

/// Whether a progress line may be drawn: stderr is a terminal. Redrawn with '\r', a line
/// in a log file or a pipe is noise.
inline bool progress_wanted() { return isatty(fileno(stderr)) != 0; }

/// How long a command runs before its progress line shows: 1 s, or the seconds in the
/// environment's ADRCSM_PROGRESS_DELAY (the tests' 0).
inline std::chrono::duration<double> progress_delay() {
  const char* given = std::getenv("ADRCSM_PROGRESS_DELAY");
  char* end = nullptr;
  const double s = given ? std::strtod(given, &end) : 1.0;
  return std::chrono::duration<double>(given && end != given && s >= 0.0 ? s : 1.0);
}

class ProgressLine {
 public:
  ProgressLine(std::string command, long total, bool quiet)
      : command_(std::move(command)), total_(total), quiet_(quiet || !progress_wanted()) {}
  ~ProgressLine() { end(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  /// Ends the line, so that the messages after it start on their own.
  void end() {
    std::lock_guard lock(mu_);
    if (shown_) std::fprintf(stderr, "\n");
    shown_ = false;
  }
  /// Redraws the line with `done` of the total and `what` after the count; thread safe.
  void show(long done, const std::string& what) {
    if (quiet_) return;
    std::lock_guard lock(mu_);
    if (!shown_ && std::chrono::steady_clock::now() - start_ < progress_delay()) return;
    shown_ = true;
    const int width = 30, filled = static_cast<int>(width * done / total_);
    // The trailing spaces clear what a longer line before left.
    std::fprintf(stderr, "\r%s [%s%s] %ld/%ld %s   ", command_.c_str(),
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done,
                 total_, what.c_str());
    std::fflush(stderr);
  }

 private:
  std::string command_;
  long total_;
  bool quiet_;
  std::mutex mu_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace adrcsm::run
