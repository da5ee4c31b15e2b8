// A progress bar on stderr with an estimate of the time left from the work done so far; one line
// per update when stderr is not a terminal.
#pragma once

#include <chrono>
#include <string>

namespace vkvol::cli {

class Progress {
 public:
  explicit Progress(double total);
  void update(double done, const std::string& what);
  void finish();
  double seconds() const;

 private:
  double total_;
  std::chrono::steady_clock::time_point start_;
  bool tty_;
};

}  // namespace vkvol::cli
