#include "bench/progress.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace vkvol::cli {

Progress::Progress(double total) : total_(total), start_(std::chrono::steady_clock::now()), tty_(::isatty(2)) {}

void Progress::update(double done, const std::string& what) {
  const double elapsed = seconds();
  const double frac = total_ > 0 ? std::min(done / total_, 1.0) : 1.0;
  const double eta = done > 0 ? elapsed * (total_ - done) / done : 0.0;
  constexpr int kWidth = 30;
  const int filled = int(frac * kWidth);
  std::string bar(std::size_t(filled), '#');
  bar.resize(kWidth, '.');
  char line[256];
  std::snprintf(line, sizeof line, "[%s] %3d%% %5.0fs elapsed, ~%4.0fs left  %s", bar.c_str(), int(frac * 100),
                elapsed, eta, what.c_str());
  std::cerr << (tty_ ? "\r" : "") << line << (tty_ ? "\033[K" : "\n") << std::flush;
}

void Progress::finish() {
  if (tty_) std::cerr << "\n";
}

double Progress::seconds() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

}  // namespace vkvol::cli
