#include "eval/reproduction/ledger.h"

#include <algorithm>
#include <dirent.h>
#include <map>
#include <sys/stat.h>
#include <tuple>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/strip.h"
#include "base/file_io.h"
#include "base/status_macros.h"
#include "base/text_proto.h"
#include "results/results_io.h"
#include "results/scoring.h"

namespace ctxrl::eval::reproduction {

absl::StatusOr<Segments> ParseSegments(absl::string_view text) {
  Segments segments;
  CTXRL_RETURN_IF_ERROR(ParseTextProto(text, "provenance segments", &segments));
  return segments;
}

absl::StatusOr<results::Provenance> ProvenanceFromSegments(const Segments& segments) {
  if (segments.segment().empty()) {
    return absl::InvalidArgumentError("the provenance has no segment");
  }
  const Segment& first = segments.segment(0);
  const Segment& last = segments.segment(segments.segment_size() - 1);
  if (last.exit_code() != 0) {
    return absl::InvalidArgumentError(absl::StrCat(
        "the run's last segment (started ", last.started(), ") exited with ", last.exit_code()));
  }
  results::Provenance provenance;
  provenance.set_commit(first.commit());
  provenance.set_build(first.build());
  provenance.set_command(first.command());
  provenance.set_variant(first.variant());
  provenance.set_started(first.started());
  provenance.set_finished(last.finished());
  provenance.set_segments(segments.segment_size());
  std::vector<std::string> cpus;
  double wall = 0.0, cpu = 0.0;
  bool dirty = false;
  for (const Segment& segment : segments.segment()) {
    if (segment.commit() != first.commit() || segment.variant() != first.variant()) {
      return absl::InvalidArgumentError(absl::StrCat(
          "the segment started ", segment.started(), " ran commit ", segment.commit(),
          " variant '", segment.variant(), "', the first ran ", first.commit(), " variant '",
          first.variant(), "': one run, one binary"));
    }
    if (std::find(cpus.begin(), cpus.end(), segment.cpu()) == cpus.end()) {
      cpus.push_back(segment.cpu());
    }
    wall += segment.wall_seconds();
    cpu += segment.cpu_seconds();
    dirty = dirty || segment.dirty();
  }
  provenance.set_dirty(dirty);
  provenance.set_cpu(absl::StrJoin(cpus, ", "));
  provenance.set_wall_seconds(wall);
  provenance.set_cpu_seconds(cpu);
  return provenance;
}

results::RunResult Compact(const results::RunResult& run) {
  results::RunResult compact = run;
  for (results::Evaluation& evaluation : *compact.mutable_evaluations()) {
    for (results::SetEvaluation& set : *evaluation.mutable_sets()) {
      for (results::ContextReturns& context : *set.mutable_contexts()) {
        if (context.episode_returns().empty()) continue;  // compacted already
        context.set_mean_return(results::ContextMeanReturn(context));
        context.set_num_episodes(context.episode_returns_size());
        context.clear_episode_returns();
      }
    }
  }
  // the last representation of each set, in their original order
  std::map<int, int> last_of_set;
  for (int i = 0; i < run.representations_size(); ++i) {
    last_of_set[run.representations(i).set()] = i;
  }
  compact.clear_representations();
  for (int i = 0; i < run.representations_size(); ++i) {
    if (last_of_set[run.representations(i).set()] == i) {
      *compact.add_representations() = run.representations(i);
    }
  }
  return compact;
}

absl::StatusOr<results::RunResult> MakeLedgerEntry(const results::RunResult& run,
                                                   const Segments& segments) {
  if (!run.complete()) {
    return absl::InvalidArgumentError(absl::StrCat("run ", run.env(), " / ", run.method(),
                                                   " / seed ", run.seed(), " is not complete"));
  }
  CTXRL_ASSIGN_OR_RETURN(results::Provenance provenance, ProvenanceFromSegments(segments));
  if (provenance.variant() != SplitMethodLabel(run.method()).variant) {
    return absl::InvalidArgumentError(
        absl::StrCat("run ", run.env(), " / ", run.method(), " / seed ", run.seed(),
                     " has variant '", SplitMethodLabel(run.method()).variant,
                     "' in its method label, its provenance says '", provenance.variant(), "'"));
  }
  results::RunResult entry = Compact(run);
  *entry.mutable_provenance() = std::move(provenance);
  entry.set_ctxrl_commit(entry.provenance().commit());
  return entry;
}

std::string LedgerPath(const std::string& ledger_dir, const results::RunResult& entry) {
  return absl::StrCat(ledger_dir, "/", entry.env(), "/", results::RunResultFileName(entry));
}

absl::StatusOr<std::string> WriteLedgerEntry(const results::RunResult& entry,
                                             const std::string& ledger_dir) {
  CTXRL_RETURN_IF_ERROR(MakeDirectories(absl::StrCat(ledger_dir, "/", entry.env())));
  const std::string path = LedgerPath(ledger_dir, entry);
  CTXRL_RETURN_IF_ERROR(results::WriteRunResult(entry, path));
  return path;
}

absl::StatusOr<Ledger> ReadLedger(const std::string& ledger_dir) {
  DIR* dir = opendir(ledger_dir.c_str());
  if (dir == nullptr) {
    return absl::NotFoundError(absl::StrCat("cannot list the ledger '", ledger_dir, "'"));
  }
  std::vector<std::string> env_dirs;
  while (const dirent* entry = readdir(dir)) {
    const std::string name = entry->d_name;
    if (name.empty() || name[0] == '.') continue;
    const std::string path = absl::StrCat(ledger_dir, "/", name);
    struct stat info;
    if (stat(path.c_str(), &info) == 0 && S_ISDIR(info.st_mode)) env_dirs.push_back(path);
  }
  closedir(dir);
  std::sort(env_dirs.begin(), env_dirs.end());
  Ledger ledger;
  for (const std::string& env_dir : env_dirs) {
    CTXRL_ASSIGN_OR_RETURN(results::ResultsDir runs, results::ResultsDir::Open(env_dir));
    for (const results::RunResult& run : runs.runs()) ledger.runs.push_back(run);
    for (const results::SkippedFile& file : runs.skipped()) {
      ledger.skipped.push_back(absl::StrCat(file.path, ": ", file.reason));
    }
  }
  std::sort(ledger.runs.begin(), ledger.runs.end(),
            [](const results::RunResult& a, const results::RunResult& b) {
              return std::forward_as_tuple(a.env(), a.method(), a.seed()) <
                     std::forward_as_tuple(b.env(), b.method(), b.seed());
            });
  return ledger;
}

CellMethod SplitMethodLabel(absl::string_view label) {
  const size_t open = label.find(" [");
  if (open == absl::string_view::npos || !absl::EndsWith(label, "]")) {
    return {std::string(label), "default"};
  }
  return {std::string(label.substr(0, open)),
          std::string(label.substr(open + 2, label.size() - open - 3))};
}

}  // namespace ctxrl::eval::reproduction
