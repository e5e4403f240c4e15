// File: rl/diagnostics_csv.h
//
// A run's training diagnostics as a CSV file (docs/experiments.md, "Training diagnostics"): one
// row every SacConfig.diagnostics_every updates, with the env steps and updates per second
// since the previous row and the agent's scalars (rl/agent.h, Agent::LastDiagnostics).
//
//   update,vector_step,wall_seconds,env_steps_per_second,updates_per_second,critic_loss,...
//
// A resumed run opens the file at the update its state was saved at: rows past it (written
// after that evaluation by the process that died) are dropped, so that the file holds every row
// once, as an uninterrupted run writes it.
#ifndef CTXRL_RL_DIAGNOSTICS_CSV_H_
#define CTXRL_RL_DIAGNOSTICS_CSV_H_

#include <cstdint>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "rl/agent.h"

namespace ctxrl::rl {

// One row's timing columns.
struct DiagnosticsTiming {
  int64_t update = 0;       // updates done (1-based)
  int64_t vector_step = 0;  // vector steps done, the random ones included
  double wall_seconds = 0;  // of the run, resumed segments included
  double env_steps_per_second = 0;
  double updates_per_second = 0;
};

class DiagnosticsCsv {
 public:
  // Opens `path` (its directory must exist): a new file when `resume_update` is 0, else the
  // existing one with its rows past `resume_update` dropped (a missing file starts anew). Errors
  // name the path.
  static absl::StatusOr<DiagnosticsCsv> Open(const std::string& path, int64_t resume_update);

  // Appends a row (and, first, the header, from these names). FailedPrecondition when the names
  // differ from the header's; errors of the write name the path.
  absl::Status Append(const DiagnosticsTiming& timing, const std::vector<Diagnostic>& values);

 private:
  std::string path_;
  std::vector<std::string> names_;  // empty until the header is written
};

}  // namespace ctxrl::rl

#endif  // CTXRL_RL_DIAGNOSTICS_CSV_H_
