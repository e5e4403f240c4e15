// File: base/command_line.cc
#include "base/command_line.h"

#include <cstdio>
#include <functional>
#include <string>

#include "absl/flags/commandlineflag.h"
#include "absl/flags/parse.h"
#include "absl/flags/reflection.h"
#include "absl/status/status.h"
#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"
#include "base/check.h"

namespace ctxrl {
namespace {

absl::Status BadArgument(absl::string_view argument, absl::string_view problem) {
  return absl::InvalidArgumentError(absl::StrCat("command line argument '", argument, "': ",
                                                 problem));
}

}  // namespace

absl::Status CheckCommandLine(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const absl::string_view argument = argv[i];
    if (argument == "--") break;
    if (!absl::StartsWith(argument, "-") || argument == "-") continue;  // positional
    absl::string_view body = argument.substr(absl::StartsWith(argument, "--") ? 2 : 1);
    const size_t equals = body.find('=');
    const bool has_value = equals != absl::string_view::npos;
    const absl::string_view name = has_value ? body.substr(0, equals) : body;
    absl::CommandLineFlag* flag = absl::FindCommandLineFlag(name);
    if (flag == nullptr && !has_value && absl::StartsWith(name, "no")) {
      // --nofoo for a boolean foo
      absl::CommandLineFlag* negated = absl::FindCommandLineFlag(name.substr(2));
      if (negated != nullptr && negated->IsOfType<bool>()) continue;
    }
    if (flag == nullptr) return BadArgument(argument, "no such flag");
    if (flag->IsRetired()) continue;
    std::string value;
    if (has_value) {
      value = std::string(body.substr(equals + 1));
    } else if (flag->IsOfType<bool>()) {
      value = "true";
    } else if (i + 1 < argc) {
      value = argv[++i];  // "--flag value"
    } else {
      return BadArgument(argument, "missing its value");
    }
    // ParseFrom sets the flag; ParseCommandLine sets it again to the same value.
    std::string error;
    if (!flag->ParseFrom(value, &error)) return BadArgument(argument, error);
  }
  return absl::OkStatus();
}

int ExitCodeFor(const absl::Status& status) {
  CTXRL_CHECK(!status.ok()) << "ExitCodeFor(OK)";
  switch (status.code()) {
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kNotFound:
    case absl::StatusCode::kFailedPrecondition:
    case absl::StatusCode::kOutOfRange:
      return kExitBadInput;
    default:
      return kExitFailed;
  }
}

int RunMain(int argc, char** argv, const char* program,
            const std::function<absl::Status()>& run) {
  if (absl::Status checked = CheckCommandLine(argc, argv); !checked.ok()) {
    std::fprintf(stderr, "%s: %s\n", program, std::string(checked.message()).c_str());
    return kExitBadInput;
  }
  absl::ParseCommandLine(argc, argv);
  const absl::Status status = run();
  if (status.ok()) return 0;
  std::fprintf(stderr, "%s: %s\n", program, status.ToString().c_str());
  return ExitCodeFor(status);
}

}  // namespace ctxrl
