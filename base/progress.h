// File: base/progress.h
//
// A one-line progress display on stderr for long runs: steps done of a total, the recent rate,
// the ETA and a caller's note (e.g. the last evaluation). On a terminal the line is redrawn in
// place about once a second; otherwise (a log file, CI) one line is printed every 10 seconds.
// A labelled bar (one of several runs sharing stderr) always prints whole lines, each starting
// with its label, every 30 seconds, so that the runs' lines do not overwrite each other.
//
//   ProgressBar progress(/*enabled=*/true, /*total=*/105000);
//   progress.Update(step, "train", "@5000 train 41.2");
//   progress.Log("evaluation @5000 ...");  // a line of its own, above the bar
//   progress.Finish();
#ifndef CTXRL_BASE_PROGRESS_H_
#define CTXRL_BASE_PROGRESS_H_

#include <chrono>
#include <cstdint>
#include <string>

namespace ctxrl {

// "42s", "3m07s", "1h05m".
std::string FormatDuration(double seconds);

class ProgressBar {
 public:
  ProgressBar(bool enabled, int64_t total, std::string label = "");

  // Shows `done` of the total, in `phase`, with `note` ("-" when empty); throttled as above,
  // except that done == total always prints.
  void Update(int64_t done, const std::string& phase, const std::string& note);
  // Prints `line` on its own line.
  void Log(const std::string& line);
  // Ends the in-place line.
  void Finish();

 private:
  using Clock = std::chrono::steady_clock;
  bool enabled_;
  int64_t total_;
  std::string label_;
  bool redraw_;  // in place, on a terminal
  Clock::time_point window_start_;
  int64_t window_done_ = 0;
  Clock::time_point last_print_;
};

}  // namespace ctxrl

#endif  // CTXRL_BASE_PROGRESS_H_
