#include "eval/figures.h"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "tools/cpp/runfiles/runfiles.h"

extern char** environ;

namespace ctxrl::eval {

absl::Status DrawFigures(const char* argv0, const std::string& out, const std::string& python) {
  std::string error;
  std::unique_ptr<bazel::tools::cpp::runfiles::Runfiles> runfiles(
      bazel::tools::cpp::runfiles::Runfiles::Create(argv0, &error));
  if (runfiles == nullptr) {
    return absl::NotFoundError(absl::StrCat("cannot find runfiles for the plot script: ", error));
  }
  const std::string script = runfiles->Rlocation("ctxrl/eval/plot_results.py");
  std::vector<std::string> args = {python, script, absl::StrCat("--tables=", out),
                                   absl::StrCat("--out=", out)};
  std::vector<char*> argv;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  pid_t pid;
  const int spawn_error =
      ::posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ);
  if (spawn_error != 0) {
    return absl::ErrnoToStatus(spawn_error, absl::StrCat("cannot run '", python, "'"));
  }
  int wait_status = 0;
  if (::waitpid(pid, &wait_status, 0) < 0) {
    return absl::ErrnoToStatus(errno, "waiting for the plot script");
  }
  if (!WIFEXITED(wait_status) || WEXITSTATUS(wait_status) != 0) {
    return absl::InternalError(absl::StrCat("'", absl::StrJoin(args, " "), "' failed (status ",
                                            wait_status, "); is python3-matplotlib installed?"));
  }
  return absl::OkStatus();
}

}  // namespace ctxrl::eval
