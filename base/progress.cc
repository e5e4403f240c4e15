#include "base/progress.h"

#include <unistd.h>

#include <cstdio>

namespace ctxrl {

std::string FormatDuration(double seconds) {
  const long long s = static_cast<long long>(seconds + 0.5);
  char buffer[32];
  if (s >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%lldh%02lldm", s / 3600, (s % 3600) / 60);
  } else if (s >= 60) {
    std::snprintf(buffer, sizeof buffer, "%lldm%02llds", s / 60, s % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%llds", s);
  }
  return buffer;
}

ProgressBar::ProgressBar(bool enabled, int64_t total, std::string label)
    : enabled_(enabled),
      total_(total),
      label_(label.empty() ? "" : label + ": "),
      redraw_(label.empty() && isatty(2) != 0),
      window_start_(Clock::now()) {}

void ProgressBar::Update(int64_t done, const std::string& phase, const std::string& note) {
  if (!enabled_) return;
  const Clock::time_point now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  const double every = redraw_ ? 1.0 : label_.empty() ? 10.0 : 30.0;
  if (done < total_ && since < every) return;
  last_print_ = now;
  // the rate since the previous line (phases differ in speed: random steps are fast)
  const double window = std::chrono::duration<double>(now - window_start_).count();
  const double rate = window > 0 ? static_cast<double>(done - window_done_) / window : 0.0;
  window_start_ = now;
  window_done_ = done;
  const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
  std::fprintf(stderr, "%s%s[%s] step %lld/%lld  %.0f steps/s  ETA %s  last eval: %s%s",
               redraw_ ? "\r\033[K" : "", label_.c_str(), phase.c_str(),
               static_cast<long long>(done), static_cast<long long>(total_), rate,
               FormatDuration(eta).c_str(), note.empty() ? "-" : note.c_str(),
               redraw_ ? "" : "\n");
  std::fflush(stderr);
}

void ProgressBar::Log(const std::string& line) {
  if (!enabled_) return;
  std::fprintf(stderr, "%s%s%s\n", redraw_ ? "\r\033[K" : "", label_.c_str(), line.c_str());
}

void ProgressBar::Finish() {
  if (enabled_ && redraw_) std::fprintf(stderr, "\n");
}

}  // namespace ctxrl
