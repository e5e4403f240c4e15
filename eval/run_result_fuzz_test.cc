// Fuzzes the RunResult reader and what //eval:aggregate computes from a result file
// (base/fuzzing.bzl): ReadRunResult on arbitrary bytes, then BuildReport over the run. Property:
// a file is read or refused, and a run is reported or refused, always with a message.
//
// Seeds (eval/fuzz/run_result): text protos encoded with
//   protoc --encode=ctxrl.results.RunResult results/results.proto < seed.textproto
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <string>

#include "base/check.h"
#include "base/file_io.h"
#include "eval/report.h"
#include "results/results_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path =
      (std::filesystem::temp_directory_path() /
       ("run_result_fuzz_" + std::to_string(getpid()) + ".runresult.pb"))
          .string();
  CTXRL_CHECK(ctxrl::WriteFileAtomically(
                  path, std::string(reinterpret_cast<const char*>(data), size))
                  .ok());
  const absl::StatusOr<ctxrl::results::RunResult> run = ctxrl::results::ReadRunResult(path);
  if (!run.ok()) {
    CTXRL_CHECK(!run.status().message().empty()) << "an error without a message";
    return 0;
  }
  ctxrl::eval::ReportOptions options;
  options.bootstrap.reps = 50;  // the statistics, not their precision, are under test
  options.tsne_max_points = 40;
  options.tsne_threads = 1;
  const auto report = ctxrl::eval::BuildReport({*run}, options);
  if (!report.ok()) {
    CTXRL_CHECK(!report.status().message().empty()) << "an error without a message";
  }
  return 0;
}
