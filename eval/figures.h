// File: eval/figures.h
//
// Draws a report's figures: runs eval/plot_results.py (matplotlib) on the tables WriteReport
// wrote. The script is run with a given interpreter rather than through a py_binary: Bazel
// 4.2's autodetected Python toolchain takes the first `python3` on PATH, which need not be the
// Debian interpreter that has python3-matplotlib.
#ifndef CTXRL_EVAL_FIGURES_H_
#define CTXRL_EVAL_FIGURES_H_

#include <string>

#include "absl/status/status.h"

namespace ctxrl::eval {

// Runs `python` eval/plot_results.py --tables=DIR --out=DIR, finding the script in the
// runfiles of the binary started as `argv0` (which must have eval/plot_results.py as data).
// NotFound without runfiles; the errno of a failed spawn; InternalError naming the command if
// the script fails.
absl::Status DrawFigures(const char* argv0, const std::string& dir, const std::string& python);

}  // namespace ctxrl::eval

#endif  // CTXRL_EVAL_FIGURES_H_
