#include "common/core/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace travel {

namespace {

// 42 s, 3m07s, 1h02m.
std::string duration_text(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buffer[32];
  if (s < 60) std::snprintf(buffer, sizeof buffer, "%lds", s);
  else if (s < 3600) std::snprintf(buffer, sizeof buffer, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  return buffer;
}

// 12/s, 1.5/s, 0.25/s: slow model-server runs still read as more than zero.
std::string rate_text(double rate) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, rate >= 10 ? "%.0f/s" : rate >= 1 ? "%.1f/s" : "%.2f/s", rate);
  return buffer;
}

}  // namespace

Progress::Progress(std::string label, size_t total, std::string unit)
    : label_(std::move(label)), unit_(std::move(unit)), total_(total), terminal_(isatty(STDERR_FILENO)), start_(std::chrono::steady_clock::now()) {}

void Progress::update(size_t done, size_t failed) {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0;
  const std::string eta = done >= total_ ? "done" : rate > 0 ? "ETA " + duration_text((total_ - done) / rate) : "ETA ?";
  if (terminal_) {
    const int width = 30;
    const int filled = total_ ? static_cast<int>(width * done / total_) : width;
    std::fprintf(stderr, "\r%s [%.*s%*s] %zu/%zu  %zu failed  %s  %s elapsed  %s   ", label_.c_str(), filled,
                 "##############################", width - filled, "", done, total_, failed, rate_text(rate).c_str(),
                 duration_text(elapsed).c_str(), eta.c_str());
    std::fflush(stderr);
  } else if (done == total_ || done * 10 / std::max<size_t>(total_, 1) > last_reported_ * 10 / std::max<size_t>(total_, 1)) {
    std::fprintf(stderr, "%s: %zu/%zu %s, %zu failed, %s, %s elapsed, %s\n", label_.c_str(), done, total_, unit_.c_str(), failed,
                 rate_text(rate).c_str(), duration_text(elapsed).c_str(), eta.c_str());
  }
  last_reported_ = done;
}

void Progress::finish() {
  if (finished_) return;
  finished_ = true;
  if (terminal_) std::fprintf(stderr, "\n");
}

}  // namespace travel
