// File: base/command_line.h
//
// The one way every ctxrl binary starts and ends, so that users and scripts can tell bad input
// from a failed run by the exit code alone:
//   0  done
//   2  bad input: an unknown flag, a flag value that does not parse, or an error status that
//      names bad input (InvalidArgument, NotFound, FailedPrecondition, OutOfRange); nothing
//      was written
//   1  the run itself failed (a non-finite loss, a full disk, an internal error)
// The error is one line on stderr, "<program>: <message>".
//
//   int main(int argc, char** argv) {
//     return ctxrl::RunMain(argc, argv, "train", "trains a method ...; usage: train --env=di ...",
//                           Run);
//   }
#ifndef CTXRL_BASE_COMMAND_LINE_H_
#define CTXRL_BASE_COMMAND_LINE_H_

#include <functional>
#include <string>
#include <vector>

#include "absl/status/status.h"

namespace ctxrl {

inline constexpr int kExitBadInput = 2;
inline constexpr int kExitFailed = 1;

// OK if every "--name[=value]" argument (before a bare "--") names a defined flag and its value
// parses, or is one of absl's usage flags (RunMain); else InvalidArgument naming the argument.
// Absl's own parser would print its errors and exit with 1, which reads as a failed run.
absl::Status CheckCommandLine(int argc, char** argv);

// The values of every occurrence of the flag `name` on the command line, in order
// ("--name=V", "--name V", one dash or two; up to a bare "--"), for a flag that may be repeated:
// absl keeps only the last. Other flags' values given as the next argument are skipped as absl
// skips them. Occurrences inside a --flagfile are not seen.
std::vector<std::string> RepeatedFlagValues(int argc, char** argv, const std::string& name);

// kExitBadInput for the codes that name bad input, else kExitFailed. REQUIRES: !status.ok().
int ExitCodeFor(const absl::Status& status);

// CheckCommandLine, absl's parser, then run(); the exit code as above. `usage` is the
// program's line for --help: what it does and how it is called (absl prints it after
// "<program>: "). Absl's usage flags (--help, --helpfull, --helpshort, --helppackage,
// --helpon=, --helpmatch=, --version, --only_check_args) print what absl prints for them on
// stdout and end with 0 without running: asking for help is done, not a failed run (absl's
// own ParseCommandLine would exit 1).
int RunMain(int argc, char** argv, const char* program, const char* usage,
            const std::function<absl::Status()>& run);

// The same for a program that takes positional arguments: run gets them in order, without
// argv[0] and the flags ("show FILE": {"FILE"}).
int RunMain(int argc, char** argv, const char* program, const char* usage,
            const std::function<absl::Status(const std::vector<std::string>&)>& run);

// The same without a usage line, for a binary that calls absl::SetProgramUsageMessage itself
// (else --help opens with absl's warning that it was never called).
int RunMain(int argc, char** argv, const char* program,
            const std::function<absl::Status()>& run);

}  // namespace ctxrl

#endif  // CTXRL_BASE_COMMAND_LINE_H_
