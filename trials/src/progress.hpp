#pragma once
// Progress of a long command on stderr: a bar with the elapsed time and ETA on a terminal, one plain line
// every ~5% of the work otherwise (CI logs, files).

#include <chrono>
#include <ostream>
#include <string>

namespace graspbench::cli {

/// "42s", "3m05s", "1h02m"; "?" for a negative or non-finite value.
std::string formatDuration(double seconds);

class ProgressBar {
 public:
  /// `label` names the units in plain lines ("trials", "images", "epoch 3"); `already` counts units done
  /// before this run (resumed work), which the ETA leaves out. A null `out` prints nothing.
  ProgressBar(std::ostream* out, bool tty, std::string label, int total, int already = 0);
  /// One more unit done; `status` ("success 12/20") is shown after the counts.
  void update(const std::string& status = "");

 private:
  std::ostream* out_;
  bool tty_;
  std::string label_;
  int total_, done_, start_done_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace graspbench::cli
