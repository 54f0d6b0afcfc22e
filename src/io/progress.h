// A progress bar on standard error for long work: drawn only when standard error is a terminal
// and not --quiet, redrawn at most ten times a second, with the time left estimated from the
// rate so far. update() may be called from any one thread.
#pragma once
#include <chrono>
#include <string>

namespace anisamp {

class ProgressBar {
 public:
  ProgressBar(std::string label, bool quiet);
  ~ProgressBar();
  void update(double fraction, const std::string& detail = "");
  void finish();
  bool enabled() const { return enabled_; }

 private:
  std::string label_;
  bool enabled_ = false, finished_ = false;
  std::chrono::steady_clock::time_point start_, lastDraw_;
};

}  // namespace anisamp
