#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace pavise_host {

std::string format_duration(double s) {
  char buf[32];
  if (s < 0) s = 0;
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%.1fs", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s) / 60, static_cast<int>(s) % 60);
  else
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s) / 3600, (static_cast<int>(s) % 3600) / 60);
  return buf;
}

ProgressBar::ProgressBar(std::string label, std::size_t total, bool enabled)
    : label_(std::move(label)),
      total_(total),
      enabled_(enabled),
      tty_(isatty(2) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressBar::~ProgressBar() {
  if (!finished_) finish();
}

void ProgressBar::set_total(std::size_t total) { total_ = total; }

void ProgressBar::update(std::size_t done) {
  done_ = done;
  draw(false);
}

void ProgressBar::finish() {
  if (finished_) return;
  finished_ = true;
  if (total_ > 0) done_ = done_ > total_ ? done_ : total_;
  draw(true);
  if (enabled_ && tty_) std::fputc('\n', stderr);
}

void ProgressBar::draw(bool force) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double frac = total_ > 0 ? static_cast<double>(done_) / static_cast<double>(total_) : 0.0;
  const double eta = frac > 0.0 ? elapsed * (1.0 - frac) / frac : 0.0;
  if (tty_) {
    if (!force && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    constexpr int kWidth = 30;
    const int filled = static_cast<int>(frac * kWidth + 0.5);
    std::string bar(static_cast<std::size_t>(filled > kWidth ? kWidth : filled), '#');
    bar.resize(kWidth, '.');
    std::fprintf(stderr, "\r%-18s [%s] %5.1f%% %zu/%zu  elapsed %s  ETA %s   ", label_.c_str(), bar.c_str(),
                 100.0 * frac, done_, total_, format_duration(elapsed).c_str(), format_duration(eta).c_str());
    std::fflush(stderr);
  } else {
    const int decile = static_cast<int>(frac * 10.0);
    if (decile == last_decile_ && (!force || done_ == last_done_)) return;  // finish() after 100 %: no repeat
    last_done_ = done_;
    last_decile_ = decile;
    std::fprintf(stderr, "%s: %5.1f%% %zu/%zu elapsed %s ETA %s\n", label_.c_str(), 100.0 * frac, done_, total_,
                 format_duration(elapsed).c_str(), format_duration(eta).c_str());
  }
}

}  // namespace pavise_host
