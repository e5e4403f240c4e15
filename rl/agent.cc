#include "rl/agent.h"

#include "absl/strings/str_cat.h"
#include "base/file_io.h"
#include "base/status_macros.h"

namespace ctxrl::rl {

absl::Status Agent::SaveCheckpoint(const std::string& path) const {
  absl::StatusOr<std::string> state = SaveState();
  if (!state.ok()) {
    return absl::Status(state.status().code(),
                        absl::StrCat(state.status().message(), " (checkpoint '", path, "')"));
  }
  return WriteFileAtomically(path, *state);
}

absl::Status Agent::LoadCheckpoint(const std::string& path) {
  CTXRL_ASSIGN_OR_RETURN(const std::string state, ReadFile(path));
  return LoadState(state, absl::StrCat("checkpoint '", path, "'"));
}

}  // namespace ctxrl::rl
