#include "progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace graspbench::cli {

std::string formatDuration(double s) {
  char buf[32];
  if (!std::isfinite(s) || s < 0) return "?";
  const int t = int(std::lround(s));
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%dh%02dm", t / 3600, (t / 60) % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%dm%02ds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%ds", t);
  return buf;
}

ProgressBar::ProgressBar(std::ostream* out, bool tty, std::string label, int total, int already)
    : out_(out),
      tty_(tty),
      label_(std::move(label)),
      total_(total),
      done_(already),
      start_done_(already),
      start_(std::chrono::steady_clock::now()) {}

void ProgressBar::update(const std::string& status) {
  if (!out_) return;
  ++done_;
  const int ran = done_ - start_done_;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = ran > 0 ? elapsed / ran * (total_ - done_) : NAN;
  const std::string extra = status.empty() ? "" : "  " + status;
  if (tty_) {
    const int width = 30, filled = total_ ? std::clamp(width * done_ / total_, 0, width) : width;
    const std::string bar = std::string(size_t(filled), '#') + std::string(size_t(width - filled), '.');
    *out_ << "\r[" << bar << "] " << done_ << "/" << total_ << extra << "  elapsed " << formatDuration(elapsed)
          << "  ETA " << formatDuration(eta) << "   " << (done_ == total_ ? "\n" : "") << std::flush;
  } else {
    const int step = std::max(1, total_ / 20);
    if (done_ % step == 0 || done_ == total_)
      *out_ << label_ << ": " << done_ << "/" << total_ << " done" << (status.empty() ? "" : ", " + status)
            << ", elapsed " << formatDuration(elapsed) << ", ETA " << formatDuration(eta) << "\n"
            << std::flush;
  }
}

}  // namespace graspbench::cli
