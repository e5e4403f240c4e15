// make_synthetic_results: writes a synthetic results directory (eval/synthetic_results.h)
// for tests and demos of //eval:aggregate.
//
//   bazel run //eval:make_synthetic_results -- --out=/tmp/results --seeds=10 --with_bad_files
//
// --with_bad_files adds one file of garbage, one truncated run and one run not marked
// complete, which aggregate must report and skip.
#include <sys/stat.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "absl/flags/flag.h"
#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"
#include "base/command_line.h"
#include "base/status_macros.h"
#include "eval/synthetic_results.h"
#include "results/results.pb.h"
#include "results/results_io.h"

ABSL_FLAG(std::string, out, "", "directory to write into; created if missing (required)");
ABSL_FLAG(std::string, envs, "di,di_friction,ode,cartpole,ball_in_cup,walker",
          "comma-separated environments");
ABSL_FLAG(std::string, methods, "DR,Concat,DMA,DMA*,DMA*-SH",
          "comma-separated method names, worst first (the synthetic returns rise along the list)");
ABSL_FLAG(int, seeds, 5, "seeds per (env, method)");
ABSL_FLAG(int, first_seed, 0, "the first seed: seeds first_seed .. first_seed + seeds - 1");
ABSL_FLAG(int64_t, learning_starts, 1000, "the budget's random-action steps, in config_text");
ABSL_FLAG(int, z_samples, 100, "z samples per context (0: no representation samples)");
ABSL_FLAG(bool, with_bad_files, false, "also write a corrupt, a truncated and a partial file");

namespace ctxrl::eval {
namespace {

absl::Status Main() {
  std::string out = absl::GetFlag(FLAGS_out);
  if (out.empty()) return absl::InvalidArgumentError("--out is required");
  if (const char* cwd = std::getenv("BUILD_WORKING_DIRECTORY"); cwd != nullptr && out[0] != '/') {
    out = absl::StrCat(cwd, "/", out);
  }
  if (::mkdir(out.c_str(), 0755) != 0 && errno != EEXIST) {
    return absl::ErrnoToStatus(errno, absl::StrCat("cannot create directory '", out, "'"));
  }
  if (absl::GetFlag(FLAGS_first_seed) < 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--first_seed=", absl::GetFlag(FLAGS_first_seed), "; expected >= 0"));
  }
  SyntheticOptions options;
  options.envs = absl::StrSplit(absl::GetFlag(FLAGS_envs), ',', absl::SkipEmpty());
  options.methods = absl::StrSplit(absl::GetFlag(FLAGS_methods), ',', absl::SkipEmpty());
  options.seeds = absl::GetFlag(FLAGS_seeds);
  options.first_seed = absl::GetFlag(FLAGS_first_seed);
  options.learning_starts = absl::GetFlag(FLAGS_learning_starts);
  options.z_samples = absl::GetFlag(FLAGS_z_samples);
  options.representation = options.z_samples > 0;
  CTXRL_RETURN_IF_ERROR(WriteSyntheticResults(out, options));
  if (absl::GetFlag(FLAGS_with_bad_files)) {
    CTXRL_RETURN_IF_ERROR(WriteFileAtomically(absl::StrCat(out, "/corrupt.runresult.pb"),
                                              "\x0a\xff\xff\xff garbage"));
    const std::string bytes = MakeSyntheticRun(options.envs[0], 0, 99, options).SerializeAsString();
    CTXRL_RETURN_IF_ERROR(WriteFileAtomically(absl::StrCat(out, "/truncated.runresult.pb"),
                                              bytes.substr(0, bytes.size() / 3)));
    results::RunResult running = MakeSyntheticRun(options.envs[0], 0, 98, options);
    running.set_complete(false);
    CTXRL_RETURN_IF_ERROR(results::WriteRunResultToDir(running, out).status());
  }
  std::cerr << "wrote synthetic results to " << out << "\n";
  return absl::OkStatus();
}

}  // namespace
}  // namespace ctxrl::eval

int main(int argc, char** argv) {
  return ctxrl::RunMain(argc, argv, "make_synthetic_results",
                        "writes a results directory of synthetic RunResults for tests and demos "
                        "of aggregate; usage: make_synthetic_results --out=DIR [--seeds=5] "
                        "[--with_bad_files]",
                        ctxrl::eval::Main);
}
