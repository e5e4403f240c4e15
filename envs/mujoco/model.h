// File: envs/mujoco/model.h
//
// Owning handles for MuJoCo 2.2.2's mjModel / mjData, model loading that reports MuJoCo's own
// error text as an absl::Status, and the health check that turns a diverged simulation into an
// error instead of MuJoCo's silent reset.
//
//   CTXRL_ASSIGN_OR_RETURN(std::string xml, ReadRunfile("ctxrl/envs/mujoco/cartpole.xml"));
//   CTXRL_ASSIGN_OR_RETURN(MjModelPtr model, LoadModelFromString(xml));
//   MjDataPtr data = MakeData(*model);
//   WarningCounts seen = WarningCounts::Of(*data);
//   mj_step(model.get(), data.get());
//   CTXRL_RETURN_IF_ERROR(CheckSimulatorHealth(*data, seen));
//
// Every loader installs, once per process, handlers for MuJoCo's global error and warning hooks
// (InstallMujocoHandlers): a MuJoCo error (out of arena memory, a corrupt model) prints
// "MuJoCo error: <text>" to stderr and aborts, where MuJoCo's default would print to stdout
// and exit(1); a warning goes to stderr instead of stdout plus a MUJOCO_LOG.TXT file in the
// working directory.
#ifndef CTXRL_ENVS_MUJOCO_MODEL_H_
#define CTXRL_ENVS_MUJOCO_MODEL_H_

#include <mujoco/mujoco.h>

#include <array>
#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace ctxrl::envs::mujoco {

struct MjModelDeleter {
  void operator()(mjModel* model) const { mj_deleteModel(model); }
};
struct MjDataDeleter {
  void operator()(mjData* data) const { mj_deleteData(data); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// Installs the process-wide mju_user_error / mju_user_warning handlers described above. Safe
// to call any number of times from any thread; only the first call installs. The loaders below
// call it. Note: MuJoCo's compiler swaps these global hooks during mj_loadXML, so a warning
// raised by mj_step on another thread while a model compiles may be reported by the compiler.
void InstallMujocoHandlers();

// Compiles the MJCF document `xml` (the file's text, not a path) through an in-memory VFS.
// InvalidArgument carrying MuJoCo's parser/compiler message (which names the element and line)
// if the model does not compile. The document may not include other files.
absl::StatusOr<MjModelPtr> LoadModelFromString(absl::string_view xml);

// Compiles the MJCF file at `path`. InvalidArgument with MuJoCo's message (including a missing
// or unreadable file).
absl::StatusOr<MjModelPtr> LoadModelFromFile(const std::string& path);

// The contents of the Bazel runfile `runfile_path` ("ctxrl/envs/mujoco/cartpole.xml"), found
// through the runfiles of the running binary (located from /proc/self/exe, so it works in
// tests, `bazel run` and binaries started directly). NotFound naming the path if the runfiles
// cannot be located or the file does not exist or cannot be read.
absl::StatusOr<std::string> ReadRunfile(const std::string& runfile_path);

// A fresh mjData for `model`, in the model's reference state (mj_resetData). Aborts (through
// the installed error handler) only if MuJoCo cannot allocate it.
MjDataPtr MakeData(const mjModel& model);

// A deep copy of `model` (mj_copyModel), e.g. to edit one field.
MjModelPtr CopyModel(const mjModel& model);

// A copy of `model` under gravity (0, 0, -`gravity`) m/s^2 with every actuator's gear scaled by
// `gear_scale`, its derived constants (actuator_acc0 ...) recomputed: the gravity and
// actuator-strength contexts of walker, walker2d and hopper, which edit the compiled model as the
// reference does.
MjModelPtr WithGravityAndGearScale(const mjModel& model, double gravity, double gear_scale);

// mjData's warning counters (mjData::warning[i].number) as last seen.
struct WarningCounts {
  std::array<int, mjNWARNING> number{};

  // The counters of `data` now.
  static WarningCounts Of(const mjData& data);
};

// True for the warnings that mean the simulation state is invalid or lost: bad qpos / qvel /
// qacc / ctrl (MuJoCo 2.2.2 has already reset the state when it raises these) and full
// contact / constraint buffers (contacts were dropped, so the step's physics is wrong).
// mjWARN_INERTIA (a compile-time fact) and mjWARN_VGEOMFULL (rendering) are not.
bool IsSimulationFailure(int warning);

// Compares `data`'s warning counters with `seen` and then sets `seen` to them. Internal naming
// the warning (MuJoCo's text, e.g. "Nan, Inf or huge value in QACC at DOF 0"), how often it was
// counted and the simulation time, if a failure warning (IsSimulationFailure) was counted
// since `seen`. A counter that changed in either direction counts: MuJoCo's reset zeroes all
// counters and then increments the one that caused it. Other warnings only update `seen`.
// Call it after mj_step (once per control step suffices: the counters accumulate across
// substeps) and end the episode on an error.
absl::Status CheckSimulatorHealth(const mjData& data, WarningCounts& seen);

// Internal naming the first element if data.qpos or data.qvel holds a NaN, an infinity or a
// magnitude above mjMAXVAL (MuJoCo's own bad-state test), else OK. For states MuJoCo has not
// checked yet: after the last RK4 step, MuJoCo checks the state only when the next step starts.
absl::Status CheckStateIsFinite(const mjModel& model, const mjData& data);

}  // namespace ctxrl::envs::mujoco

#endif  // CTXRL_ENVS_MUJOCO_MODEL_H_
