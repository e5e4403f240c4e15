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

ProgressBar::ProgressBar(bool enabled, int64_t total)
    : enabled_(enabled), total_(total), tty_(isatty(2) != 0), window_start_(Clock::now()) {}

void ProgressBar::Update(int64_t done, const std::string& phase, const std::string& note) {
  if (!enabled_) return;
  const Clock::time_point now = Clock::now();
  const double since = std::chrono::duration<double>(now - last_print_).count();
  if (done < total_ && since < (tty_ ? 1.0 : 10.0)) return;
  last_print_ = now;
  // the rate since the previous line (phases differ in speed: random steps are fast)
  const double window = std::chrono::duration<double>(now - window_start_).count();
  const double rate = window > 0 ? static_cast<double>(done - window_done_) / window : 0.0;
  window_start_ = now;
  window_done_ = done;
  const double eta = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
  std::fprintf(stderr, "%s[%s] step %lld/%lld  %.0f steps/s  ETA %s  last eval: %s%s",
               tty_ ? "\r\033[K" : "", phase.c_str(), static_cast<long long>(done),
               static_cast<long long>(total_), rate, FormatDuration(eta).c_str(),
               note.empty() ? "-" : note.c_str(), tty_ ? "" : "\n");
  std::fflush(stderr);
}

void ProgressBar::Log(const std::string& line) {
  if (!enabled_) return;
  std::fprintf(stderr, "%s%s\n", tty_ ? "\r\033[K" : "", line.c_str());
}

void ProgressBar::Finish() {
  if (enabled_ && tty_) std::fprintf(stderr, "\n");
}

}  // namespace ctxrl
