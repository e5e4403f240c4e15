#include "rl/diagnostics_csv.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>

#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "base/file_io.h"
#include "base/status_macros.h"

namespace ctxrl::rl {
namespace {

constexpr char kTimingHeader[] =
    "update,vector_step,wall_seconds,env_steps_per_second,updates_per_second";
constexpr int kTimingColumns = 5;

}  // namespace

absl::StatusOr<DiagnosticsCsv> DiagnosticsCsv::Open(const std::string& path,
                                                    int64_t resume_update) {
  DiagnosticsCsv csv;
  csv.path_ = path;
  std::string kept;
  if (resume_update > 0 && access(path.c_str(), F_OK) == 0) {
    CTXRL_ASSIGN_OR_RETURN(const std::string text, ReadFile(path));
    std::vector<std::string> lines = absl::StrSplit(text, '\n', absl::SkipEmpty());
    for (size_t i = 0; i < lines.size(); ++i) {
      if (i == 0) {
        std::vector<std::string> header = absl::StrSplit(lines[0], ',');
        if (header.size() > kTimingColumns) {
          csv.names_.assign(header.begin() + kTimingColumns, header.end());
        }
        kept += lines[0] + "\n";
        continue;
      }
      int64_t update = 0;
      const std::string first = lines[i].substr(0, lines[i].find(','));
      // a torn last line (the process died while writing it) fails to parse or lacks columns
      if (!absl::SimpleAtoi(first, &update) ||
          static_cast<size_t>(std::count(lines[i].begin(), lines[i].end(), ',')) + 1 !=
              kTimingColumns + csv.names_.size()) {
        continue;
      }
      if (update <= resume_update) kept += lines[i] + "\n";
    }
  }
  CTXRL_RETURN_IF_ERROR(WriteFileAtomically(path, kept));
  return csv;
}

absl::Status DiagnosticsCsv::Append(const DiagnosticsTiming& timing,
                                    const std::vector<Diagnostic>& values) {
  std::string text;
  if (names_.empty()) {
    for (const Diagnostic& d : values) names_.push_back(d.name);
    text = absl::StrCat(kTimingHeader, names_.empty() ? "" : ",", absl::StrJoin(names_, ","),
                        "\n");
  } else {
    bool same = names_.size() == values.size();
    for (size_t i = 0; same && i < values.size(); ++i) same = names_[i] == values[i].name;
    if (!same) {
      return absl::FailedPreconditionError(absl::StrCat(
          "'", path_, "' has the columns ", absl::StrJoin(names_, ","), ", this run's agent ",
          absl::StrJoin(values, ",", [](std::string* out, const Diagnostic& d) {
            out->append(d.name);
          })));
    }
  }
  absl::StrAppendFormat(&text, "%d,%d,%.3f,%.1f,%.2f", timing.update, timing.vector_step,
                        timing.wall_seconds, timing.env_steps_per_second,
                        timing.updates_per_second);
  for (const Diagnostic& d : values) absl::StrAppendFormat(&text, ",%.9g", d.value);
  text += "\n";
  const int fd = open(path_.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    return absl::ErrnoToStatus(errno, absl::StrCat("cannot open '", path_, "' to append"));
  }
  const absl::Status written = WriteAll(fd, text, path_);
  close(fd);
  return written;
}

}  // namespace ctxrl::rl
