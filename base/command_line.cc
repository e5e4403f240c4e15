// File: base/command_line.cc
#include "base/command_line.h"

#include <cstdio>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "absl/flags/commandlineflag.h"
#include "absl/flags/internal/parse.h"
#include "absl/flags/internal/program_name.h"
#include "absl/flags/internal/usage.h"
#include "absl/flags/reflection.h"
#include "absl/flags/usage.h"
#include "absl/flags/usage_config.h"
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

// Absl's usage flags are no ABSL_FLAGs (FindCommandLineFlag does not know them): its parser
// recognises these names itself (absl/flags/usage_config.h), each with or without "=value".
bool IsUsageFlag(absl::string_view name) {
  for (absl::string_view usage : {"help", "helpfull", "helpshort", "helppackage", "helpon",
                                  "helpmatch", "version", "only_check_args"}) {
    if (name == usage) return true;
  }
  return false;
}

// Sets the flags and fills `positional`; false if a usage flag was given (its help printed).
// Absl's ParseCommandLine would std::exit(1) after the help; abseil 20220623 (Debian 12) has no
// public parser that leaves the usage flags to the caller, so this takes the internal one that
// ParseCommandLine itself calls.
bool ParseFlags(int argc, char** argv, std::vector<std::string>* positional) {
  namespace fi = absl::flags_internal;
  const std::vector<char*> rest =
      fi::ParseCommandLineImpl(argc, argv, fi::ArgvListAction::kRemoveParsedArgs,
                               fi::UsageFlagsAction::kIgnoreUsage,
                               fi::OnUndefinedFlag::kAbortIfUndefined);
  if (fi::HandleUsageFlags(std::cout, absl::ProgramUsageMessage()) != -1) {
    std::cout.flush();
    return false;
  }
  positional->assign(rest.begin() + (rest.empty() ? 0 : 1), rest.end());  // not argv[0]
  return true;
}

// For --version: absl's default reports how absl itself was compiled (Debian's build says
// "Debug build"), not this binary.
std::string VersionString() {
#ifdef NDEBUG
  const char* build = "optimised build (NDEBUG)";
#else
  const char* build = "debug build (NDEBUG not defined)";
#endif
  return absl::StrCat(absl::flags_internal::ShortProgramInvocationName(), " (ctxrl), ", build,
                      "\n");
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
    // as absl: a defined flag first, then a usage flag (which never takes the next argument)
    if (flag == nullptr && IsUsageFlag(name)) continue;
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

std::vector<std::string> RepeatedFlagValues(int argc, char** argv, const std::string& name) {
  std::vector<std::string> values;
  for (int i = 1; i < argc; ++i) {
    const absl::string_view argument = argv[i];
    if (argument == "--") break;
    if (!absl::StartsWith(argument, "-") || argument == "-") continue;  // positional
    const absl::string_view body = argument.substr(absl::StartsWith(argument, "--") ? 2 : 1);
    const size_t equals = body.find('=');
    const bool has_value = equals != absl::string_view::npos;
    const absl::string_view flag_name = has_value ? body.substr(0, equals) : body;
    // as CheckCommandLine: a non-boolean flag without "=value" takes the next argument
    const absl::CommandLineFlag* flag = absl::FindCommandLineFlag(flag_name);
    const bool takes_next =
        !has_value && flag != nullptr && !flag->IsOfType<bool>() && i + 1 < argc;
    const std::string value =
        has_value ? std::string(body.substr(equals + 1)) : takes_next ? argv[i + 1] : "";
    if (takes_next) ++i;
    if (flag_name == name && (has_value || takes_next)) values.push_back(value);
  }
  return values;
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

int RunMain(int argc, char** argv, const char* program, const char* usage,
            const std::function<absl::Status(const std::vector<std::string>&)>& run) {
  if (usage != nullptr) absl::SetProgramUsageMessage(usage);
  absl::FlagsUsageConfig config;
  config.version_string = &VersionString;
  absl::SetFlagsUsageConfig(config);
  if (absl::Status checked = CheckCommandLine(argc, argv); !checked.ok()) {
    std::fprintf(stderr, "%s: %s\n", program, std::string(checked.message()).c_str());
    return kExitBadInput;
  }
  std::vector<std::string> positional;
  if (!ParseFlags(argc, argv, &positional)) return 0;
  const absl::Status status = run(positional);
  if (status.ok()) return 0;
  std::fprintf(stderr, "%s: %s\n", program, status.ToString().c_str());
  return ExitCodeFor(status);
}

int RunMain(int argc, char** argv, const char* program, const char* usage,
            const std::function<absl::Status()>& run) {
  return RunMain(argc, argv, program, usage,
                 [&run](const std::vector<std::string>&) { return run(); });
}

int RunMain(int argc, char** argv, const char* program,
            const std::function<absl::Status()>& run) {
  return RunMain(argc, argv, program, /*usage=*/nullptr, run);
}

}  // namespace ctxrl
