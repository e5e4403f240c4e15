#include "results/results_io.h"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <map>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "base/status_macros.h"
#include "results/results.pb.h"

namespace ctxrl::results {
namespace {

absl::Status ErrnoError(int error, absl::string_view what, absl::string_view path) {
  return absl::ErrnoToStatus(error, absl::StrCat(what, " '", path, "'"));
}

std::string JoinPath(absl::string_view dir, absl::string_view name) {
  if (dir.empty() || absl::EndsWith(dir, "/")) return absl::StrCat(dir, name);
  return absl::StrCat(dir, "/", name);
}

std::string EscapeName(absl::string_view name) {
  std::string out;
  for (char c : name) {
    const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                       c == '_' || c == '-' || c == '.';
    if (plain) {
      out.push_back(c);
    } else if (c == '*') {
      out += "-star";
    } else {
      out.push_back('_');
    }
  }
  return out;
}

}  // namespace

absl::Status WriteRunResult(const RunResult& result, const std::string& path) {
  std::string bytes;
  if (!result.SerializeToString(&bytes)) {
    return absl::InternalError(absl::StrCat("cannot serialise the run result for '", path, "'"));
  }
  return WriteFileAtomically(path, bytes);
}

absl::StatusOr<RunResult> ReadRunResult(const std::string& path) {
  CTXRL_ASSIGN_OR_RETURN(std::string bytes, ReadFile(path));
  RunResult result;
  if (!result.ParseFromString(bytes)) {
    return absl::DataLossError(
        absl::StrCat("'", path, "' is not a RunResult (", bytes.size(), " bytes do not parse)"));
  }
  return result;
}

std::string RunFileStem(const std::string& env, const std::string& method, int64_t seed) {
  return absl::StrCat(EscapeName(env), "__", EscapeName(method), "__seed", seed);
}

std::string RunResultFileName(const RunResult& result) {
  return absl::StrCat(RunFileStem(result.env(), result.method(), result.seed()),
                      kRunResultSuffix);
}

absl::StatusOr<std::string> WriteRunResultToDir(const RunResult& result, const std::string& dir) {
  std::string path = JoinPath(dir, RunResultFileName(result));
  CTXRL_RETURN_IF_ERROR(WriteRunResult(result, path));
  return path;
}

absl::StatusOr<ResultsDir> ResultsDir::Open(const std::string& dir) {
  DIR* handle = ::opendir(dir.c_str());
  if (handle == nullptr) return ErrnoError(errno, "cannot list results directory", dir);
  std::vector<std::string> names;
  while (const dirent* entry = ::readdir(handle)) {
    const absl::string_view name = entry->d_name;
    if (name == "." || name == "..") continue;
    names.emplace_back(name);
  }
  ::closedir(handle);
  std::sort(names.begin(), names.end());

  ResultsDir results;
  results.dir_ = dir;
  // (env, method, seed) -> index into runs_ and run_paths_
  std::map<std::tuple<std::string, std::string, int64_t>, size_t> taken;
  for (const std::string& name : names) {
    const std::string path = JoinPath(dir, name);
    struct stat info;
    if (::stat(path.c_str(), &info) != 0) {
      results.skipped_.push_back(
          {path, absl::StrCat("corrupt: ", ErrnoError(errno, "cannot stat", path).message())});
      continue;
    }
    // subdirectories, and hidden files (a sweep's lock), are not the directory's runs
    if (S_ISDIR(info.st_mode) || absl::StartsWith(name, ".")) continue;
    if (absl::StrContains(name, absl::StrCat(kRunResultSuffix, ".tmp."))) {
      results.skipped_.push_back(
          {path, "partial: temporary file of an interrupted or ongoing write"});
      continue;
    }
    if (!absl::EndsWith(name, kRunResultSuffix)) {
      results.skipped_.push_back(
          {path, absl::StrCat("unrecognised: name does not end in ", kRunResultSuffix)});
      continue;
    }
    absl::StatusOr<RunResult> run = ReadRunResult(path);
    if (!run.ok()) {
      results.skipped_.push_back({path, absl::StrCat("corrupt: ", run.status().message())});
      continue;
    }
    if (run->env().empty() || run->method().empty()) {
      results.skipped_.push_back({path, "corrupt: env or method is empty"});
      continue;
    }
    if (!run->complete()) {
      results.skipped_.push_back(
          {path, "partial: run is not marked complete (still running, or truncated)"});
      continue;
    }
    auto key = std::make_tuple(run->env(), run->method(), run->seed());
    auto [it, inserted] = taken.emplace(key, results.runs_.size());
    if (!inserted) {
      results.skipped_.push_back({path, absl::StrCat("duplicate: same env, method and seed as '",
                                                     results.run_paths_[it->second], "'")});
      continue;
    }
    results.runs_.push_back(*std::move(run));
    results.run_paths_.push_back(path);
  }
  // sorted by (env, method, seed), the order of `taken`, with their paths
  std::vector<RunResult> runs;
  std::vector<std::string> paths;
  for (const auto& [key, index] : taken) {
    runs.push_back(std::move(results.runs_[index]));
    paths.push_back(std::move(results.run_paths_[index]));
  }
  results.runs_ = std::move(runs);
  results.run_paths_ = std::move(paths);
  return results;
}

std::string ResultsDir::SkippedReport() const {
  std::string report;
  for (const SkippedFile& file : skipped_) {
    absl::StrAppend(&report, "skipped ", file.path, ": ", file.reason, "\n");
  }
  return report;
}

}  // namespace ctxrl::results
