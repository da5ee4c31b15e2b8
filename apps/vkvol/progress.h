// Progress of long work on stderr: on a terminal a bar with the time left (estimated from the work
// done so far) redrawn in place; otherwise a plain line at each tenth of the work, so a log
// stays short (or at every step, for work whose steps say what they are). Quiet progress prints nothing. Nothing shows until the work has run for
// `delay_seconds`, so quick work stays silent.
#pragma once

#include <chrono>
#include <mutex>
#include <string>

namespace vkvol::cli {

class Progress {
 public:
  struct Options {
    bool quiet = false;
    double delay_seconds = 0.5;
    int tty = -1;  // -1: whether stderr is a terminal; 0 or 1 to decide (tests)
    bool line_per_step = false;  // not a terminal: a line at every update, not every tenth
  };
  Progress(std::string label, double total, Options options);
  Progress(std::string label, double total) : Progress(std::move(label), total, Options{}) {}
  ~Progress() { finish(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Safe from several threads (the reference's row workers). Until some work is done there is no
  // estimate of the time left, and none is printed.
  void update(double done, const std::string& what = "");
  // Time spent on work the total does not count (the bench's CPU references): the estimate of the
  // time left leaves it out of the rate.
  void set_aside(double seconds);
  // Ends the bar's line; called by the destructor too.
  void finish();
  double seconds() const;

 private:
  std::string label_;
  double total_;
  Options options_;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
  double last_draw_ = -1.0;  // seconds, tty
  double aside_ = 0.0;       // seconds of work outside the total
  int last_tenth_ = 0;       // pipe: the tenths reported (the first line at 10 %)
  bool drawn_ = false, finished_ = false;
  std::mutex mutex_;
};

}  // namespace vkvol::cli
