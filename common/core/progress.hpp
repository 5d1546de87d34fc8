#pragma once
// Progress of a long run on stderr: a redrawn bar with rate and ETA on a terminal, a plain
// line every tenth otherwise (logs stay readable).
#include <chrono>
#include <cstddef>
#include <string>

namespace travel {

class Progress {
 public:
  // `unit` names what is counted in the plain lines ("episodes", "viewpoints").
  Progress(std::string label, size_t total, std::string unit = "episodes");
  void update(size_t done, size_t failed = 0);
  void finish();

 private:
  std::string label_;
  std::string unit_;
  size_t total_;
  bool terminal_;
  size_t last_reported_ = 0;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace travel
