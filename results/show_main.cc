// show: one RunResult file as text (results/run_text.h), or with --proto the whole message in
// protobuf text format, z samples and all.
//
//   bazel run //results:show -- runs/quick/di_friction__DR__seed0.runresult.pb
//   bazel run //results:show -- --proto FILE | less
//
// A file that does not parse as a RunResult (truncated, corrupt or another kind of file) is bad
// input: one line naming it, exit 2 (base/command_line.h). A partial run (complete not set)
// prints, marked as such.
#include <cstdio>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "base/command_line.h"
#include "base/file_io.h"
#include "base/text_proto.h"
#include "results/results.pb.h"
#include "results/results_io.h"
#include "results/run_text.h"

ABSL_FLAG(bool, proto, false,
          "print the whole RunResult in protobuf text format instead of the summary");

namespace ctxrl::results {
namespace {

absl::Status Show(const std::vector<std::string>& files) {
  if (files.size() != 1) {
    return absl::InvalidArgumentError(
        absl::StrCat("expected one FILE, got ", files.size(), " (usage: show [--proto] FILE)"));
  }
  const std::string path = CommandLinePath(files[0]);
  absl::StatusOr<RunResult> result = ReadRunResult(path);
  if (absl::IsDataLoss(result.status())) {
    // the file given is at fault, not the run: bad input
    return absl::InvalidArgumentError(
        absl::StrCat(result.status().message(), "; a truncated or corrupt file?"));
  }
  if (!result.ok()) return result.status();
  if (result->env().empty() || result->method().empty()) {
    // as ResultsDir: such bytes parse (an empty file does) but hold no run
    return absl::InvalidArgumentError(
        absl::StrCat("'", path, "' holds no run (env or method empty); an empty or corrupt file?"));
  }
  const std::string text =
      absl::GetFlag(FLAGS_proto) ? TextProtoString(*result) : RunResultText(*result);
  std::fputs(text.c_str(), stdout);
  return absl::OkStatus();
}

}  // namespace
}  // namespace ctxrl::results

int main(int argc, char** argv) {
  return ctxrl::RunMain(argc, argv, "show",
                        "prints a RunResult file: its run, config, AER per set and evaluation, "
                        "and score; usage: show [--proto] FILE",
                        ctxrl::results::Show);
}
