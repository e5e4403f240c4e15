// File: results/results_io.h
//
// Reading and writing RunResult files (results/results.proto) and listing a results
// directory (docs/experiments.md). Writes are atomic: the bytes go to a temporary file in the
// target's directory, are fsync'ed, and the file is renamed over the target, so a
// reader sees either the old file or the whole new one, and a failed write (full disk,
// unwritable directory) leaves nothing behind.
//
//   CTXRL_ASSIGN_OR_RETURN(std::string path, WriteRunResultToDir(result, "/runs/main"));
//   CTXRL_ASSIGN_OR_RETURN(ResultsDir dir, ResultsDir::Open("/runs/main"));
//   for (const RunResult& run : dir.runs()) ...;
//   std::cerr << dir.SkippedReport();  // corrupt, partial and unrecognised files
#ifndef CTXRL_RESULTS_RESULTS_IO_H_
#define CTXRL_RESULTS_RESULTS_IO_H_

#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "base/file_io.h"
#include "results/results.pb.h"

namespace ctxrl::results {

// File-name suffix of run results.
inline constexpr absl::string_view kRunResultSuffix = ".runresult.pb";

// Whole-file I/O (atomic writes, errno-based Status) lives in base/file_io.h.
using ::ctxrl::ReadFile;
using ::ctxrl::WriteFileAtomically;

// Serialises `result` (binary wire format) and writes it with WriteFileAtomically.
absl::Status WriteRunResult(const RunResult& result, const std::string& path);

// Reads and parses one result file. I/O errors as ReadFile; DataLoss if the bytes do
// not parse as a RunResult. Does not check `complete` (ResultsDir does).
absl::StatusOr<RunResult> ReadRunResult(const std::string& path);

// The canonical file name of a run: "<env>__<method>__seed<seed>.runresult.pb", with
// every character outside [A-Za-z0-9_.-] of env and method replaced by a readable
// escape ("*" -> "-star", anything else -> "_"): "di__DMA-star-SH__seed3.runresult.pb".
std::string RunResultFileName(const RunResult& result);
// The same name without the suffix, for a run's other files (its checkpoint).
std::string RunFileStem(const std::string& env, const std::string& method, int64_t seed);

// Writes `result` into directory `dir` under RunResultFileName. Returns the path.
// Errors as WriteFileAtomically.
absl::StatusOr<std::string> WriteRunResultToDir(const RunResult& result, const std::string& dir);

// A file in a results directory that was not taken as a run, and why.
struct SkippedFile {
  std::string path;
  // "corrupt: ...", "partial: ...", "duplicate: ...", "unrecognised: ...".
  std::string reason;
};

// The complete runs of a results directory. Every regular file is accounted for:
// either it is a complete, parseable, unique run (runs()) or it is in skipped() with a
// reason. Subdirectories are not entered, and hidden files (names starting with '.', such
// as a sweep's lock) are not listed.
class ResultsDir {
 public:
  // Lists and reads `dir`. NotFound / PermissionDenied (via absl::ErrnoToStatus) when
  // the directory cannot be listed; problems with single files never fail Open, they
  // are reported in skipped().
  static absl::StatusOr<ResultsDir> Open(const std::string& dir);

  const std::string& dir() const { return dir_; }

  // Complete runs, sorted by (env, method, seed).
  const std::vector<RunResult>& runs() const { return runs_; }
  // The file each of runs() was read from, in the same order.
  const std::vector<std::string>& run_paths() const { return run_paths_; }

  // Files not taken, sorted by path:
  //   corrupt      the bytes do not parse, or env / method is empty;
  //   partial      `complete` is not set (a run still going, or a truncated file), or
  //                a temporary file an interrupted write left behind;
  //   duplicate    a second file for an (env, method, seed) already taken;
  //   unrecognised a name not ending in kRunResultSuffix.
  const std::vector<SkippedFile>& skipped() const { return skipped_; }

  // One line per skipped file ("skipped <path>: <reason>\n"); empty if none.
  std::string SkippedReport() const;

 private:
  std::string dir_;
  std::vector<RunResult> runs_;
  std::vector<std::string> run_paths_;
  std::vector<SkippedFile> skipped_;
};

}  // namespace ctxrl::results

#endif  // CTXRL_RESULTS_RESULTS_IO_H_
