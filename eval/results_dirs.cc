#include "eval/results_dirs.h"

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "base/check.h"
#include "base/status_macros.h"
#include "results/results.pb.h"
#include "results/results_io.h"

namespace ctxrl::eval {

absl::StatusOr<ResultsDirs> ReadResultsDirs(const std::vector<std::string>& dirs) {
  CTXRL_CHECK(!dirs.empty()) << "ReadResultsDirs of no directory";
  ResultsDirs merged;
  merged.dirs = dirs;
  std::set<std::string> seen_dirs;
  // (env, method, seed) -> the run and its path
  std::map<std::tuple<std::string, std::string, int64_t>,
           std::pair<results::RunResult, std::string>>
      taken;
  for (const std::string& dir : dirs) {
    if (!seen_dirs.insert(dir).second) {
      return absl::InvalidArgumentError(
          absl::StrCat("results directory '", dir, "' is given twice"));
    }
    CTXRL_ASSIGN_OR_RETURN(results::ResultsDir listing, results::ResultsDir::Open(dir));
    merged.skipped_report += listing.SkippedReport();
    merged.num_skipped += static_cast<int>(listing.skipped().size());
    for (size_t i = 0; i < listing.runs().size(); ++i) {
      const results::RunResult& run = listing.runs()[i];
      const std::string& path = listing.run_paths()[i];
      auto [it, inserted] =
          taken.try_emplace(std::make_tuple(run.env(), run.method(), run.seed()), run, path);
      if (inserted) continue;
      // the same message serialises to the same bytes (no maps, no unknown fields kept apart)
      if (it->second.first.SerializeAsString() != run.SerializeAsString()) {
        return absl::InvalidArgumentError(absl::StrCat(
            "run (", run.env(), ", ", run.method(), ", seed ", run.seed(), ") is in both '",
            it->second.second, "' and '", path,
            "', and they differ; keep one of them, or give each its own method label"));
      }
      ++merged.num_identical;
      absl::StrAppend(&merged.skipped_report, "skipped ", path, ": identical: the same run as '",
                      it->second.second, "', counted once\n");
    }
  }
  for (auto& [key, run_and_path] : taken) {
    merged.runs.push_back(std::move(run_and_path.first));
    merged.run_paths.push_back(std::move(run_and_path.second));
  }
  return merged;
}

}  // namespace ctxrl::eval
