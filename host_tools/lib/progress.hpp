#pragma once
// A terminal progress bar with an ETA for long host jobs (generation, simulation). On a terminal it redraws one
// line on stderr; elsewhere (CI logs, pipes) it prints a plain line every 10 %, so logs stay short.
#include <chrono>
#include <cstddef>
#include <string>

namespace pavise_host {

class ProgressBar {
 public:
  ProgressBar(std::string label, std::size_t total, bool enabled = true);
  ~ProgressBar();
  //! Reports `done` of `total` units; cheap when called often (redraws at most every 100 ms).
  void update(std::size_t done);
  //! Changes the total (e.g. when a phase discovers its size) without resetting the clock.
  void set_total(std::size_t total);
  //! Draws the final state and a newline.
  void finish();

 private:
  void draw(bool force);
  std::string label_;
  std::size_t total_, done_ = 0, last_done_ = static_cast<std::size_t>(-1);
  bool enabled_, tty_, finished_ = false;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

//! "1h02m", "3m05s", "12.3s".
std::string format_duration(double seconds);

}  // namespace pavise_host
