#include "eval/run_launcher.h"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

#include "absl/strings/str_cat.h"
#include "base/text_proto.h"

namespace ctxrl::eval {

std::vector<std::string> TrainCommand(const std::string& train_binary, const PlannedRun& run,
                                      const std::string& results_dir) {
  return {train_binary,
          absl::StrCat("--env=", run.env),
          absl::StrCat("--method=", run.method),
          absl::StrCat("--seed=", run.seed),
          absl::StrCat("--label=", run.label),
          absl::StrCat("--out=", results_dir),
          absl::StrCat("--config=", TextProtoString(run.overrides)),
          "--progress=false"};
}

absl::StatusOr<pid_t> StartProcess(const std::vector<std::string>& command,
                                   const std::string& log_path, int core) {
  const int log = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log < 0) return absl::ErrnoToStatus(errno, absl::StrCat("cannot open log '", log_path, "'"));
  std::vector<char*> argv;
  std::vector<std::string> args = command;
  for (std::string& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(log);
    return absl::ErrnoToStatus(errno, "cannot fork");
  }
  if (pid == 0) {
    // the child: dies with the sweep (a sweep killed by kill -9 must not leave runs that hold
    // their state locks against the restarted sweep's), its output to the log, its one core,
    // then the run
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl took effect
    ::dup2(log, 1);
    ::dup2(log, 2);
    if (core >= 0) {
      cpu_set_t cpus;
      CPU_ZERO(&cpus);
      CPU_SET(core, &cpus);
      ::sched_setaffinity(0, sizeof cpus, &cpus);
    }
    ::execvp(argv[0], argv.data());  // a bare name (sbatch) is looked up in PATH
    ::_exit(127);
  }
  ::close(log);
  return pid;
}

absl::StatusOr<Finished> WaitForAny() {
  int status = 0;
  pid_t pid;
  do {
    pid = ::waitpid(-1, &status, 0);
  } while (pid < 0 && errno == EINTR);
  if (pid < 0) return absl::FailedPreconditionError("no run is running");
  Finished finished;
  finished.pid = pid;
  finished.success = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  finished.how = WIFEXITED(status) ? absl::StrCat("exit ", WEXITSTATUS(status))
                                   : absl::StrCat("signal ", WTERMSIG(status));
  return finished;
}

}  // namespace ctxrl::eval
