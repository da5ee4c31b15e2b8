#include "progress.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

namespace vkvol::cli {

Progress::Progress(std::string label, double total, Options options)
    : label_(std::move(label)),
      total_(total),
      options_(options),
      tty_(options.tty >= 0 ? options.tty == 1 : ::isatty(2) == 1),
      start_(std::chrono::steady_clock::now()) {}

void Progress::update(double done, const std::string& what) {
  if (options_.quiet) return;
  const std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  const double elapsed = seconds();
  if (elapsed < options_.delay_seconds) return;
  const double frac = total_ > 0 ? std::clamp(done / total_, 0.0, 1.0) : 1.0;
  if (tty_) {
    // About ten redraws a second at most, and the last one always.
    if (frac < 1.0 && last_draw_ >= 0.0 && elapsed - last_draw_ < 0.1) return;
    last_draw_ = elapsed;
  } else {
    const int tenth = int(std::floor(frac * 10.0));
    if (!options_.line_per_step && tenth <= last_tenth_) return;
    last_tenth_ = tenth;
  }
  char left[48] = "";
  if (done > 0)
    std::snprintf(left, sizeof left, ", ~%.0fs left",
                  std::max(elapsed - aside_, 0.0) * std::max(total_ - done, 0.0) / done);
  char line[320];
  if (tty_) {
    constexpr int kWidth = 30;
    std::string bar(std::size_t(frac * kWidth), '#');
    bar.resize(kWidth, '.');
    std::snprintf(line, sizeof line, "vkvol: %s [%s] %3d%% %4.0fs%s  %s", label_.c_str(), bar.c_str(), int(frac * 100),
                  elapsed, left, what.c_str());
    std::cerr << "\r" << line << "\033[K" << std::flush;
  } else {
    std::snprintf(line, sizeof line, "vkvol: %s %3d%% after %.1fs%s%s%s", label_.c_str(), int(frac * 100), elapsed, left,
                  what.empty() ? "" : ": ", what.c_str());
    std::cerr << line << "\n" << std::flush;
  }
  drawn_ = true;
}

void Progress::set_aside(double seconds) {
  const std::lock_guard<std::mutex> lock(mutex_);
  aside_ += std::max(seconds, 0.0);
}

void Progress::finish() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (tty_ && drawn_) std::cerr << "\n" << std::flush;
}

double Progress::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

}  // namespace vkvol::cli
