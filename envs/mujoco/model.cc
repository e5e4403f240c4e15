#include "envs/mujoco/model.h"

#include <mujoco/mujoco.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "base/check.h"
#include "tools/cpp/runfiles/runfiles.h"

namespace ctxrl::envs::mujoco {
namespace {

using ::bazel::tools::cpp::runfiles::Runfiles;

constexpr char kVfsFileName[] = "model.xml";

// must not return: MuJoCo continues with a broken state after its error hook returns
[[noreturn]] void HandleMujocoError(const char* message) {
  std::fprintf(stderr, "MuJoCo error: %s\n", message);
  std::fflush(stderr);
  std::abort();
}

void HandleMujocoWarning(const char* message) {
  std::fprintf(stderr, "MuJoCo warning: %s\n", message);
}

// mj_loadXML keeps parser state in globals in 2.2.2; serialise our calls
std::mutex& LoadMutex() {
  static std::mutex* mutex = new std::mutex;
  return *mutex;
}

std::string ErrorText(const char* error) {
  return error[0] == '\0' ? std::string("(MuJoCo gave no message)") : std::string(error);
}

}  // namespace

void InstallMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = &HandleMujocoError;
    mju_user_warning = &HandleMujocoWarning;
  });
}

absl::StatusOr<MjModelPtr> LoadModelFromString(absl::string_view xml) {
  InstallMujocoHandlers();
  // mjVFS is ~2 MB of fixed arrays: keep it off the stack
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const int size = static_cast<int>(xml.size());
  if (mj_makeEmptyFileVFS(vfs.get(), kVfsFileName, size) != 0) {
    return absl::InternalError("cannot create an in-memory MuJoCo VFS file for the model");
  }
  const int index = mj_findFileVFS(vfs.get(), kVfsFileName);
  CTXRL_CHECK_GE(index, 0) << "VFS file just created is missing";
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());

  char error[1024] = "";
  mjModel* model = nullptr;
  {
    std::lock_guard<std::mutex> lock(LoadMutex());
    model = mj_loadXML(kVfsFileName, vfs.get(), error, sizeof error);
  }
  mj_deleteVFS(vfs.get());
  if (model == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("cannot compile MJCF model from text: ", ErrorText(error)));
  }
  return MjModelPtr(model);
}

absl::StatusOr<MjModelPtr> LoadModelFromFile(const std::string& path) {
  InstallMujocoHandlers();
  char error[1024] = "";
  mjModel* model = nullptr;
  {
    std::lock_guard<std::mutex> lock(LoadMutex());
    model = mj_loadXML(path.c_str(), /*vfs=*/nullptr, error, sizeof error);
  }
  if (model == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("cannot load MJCF file '", path, "': ", ErrorText(error)));
  }
  return MjModelPtr(model);
}

absl::StatusOr<std::string> ReadRunfile(const std::string& runfile_path) {
  // one Runfiles per process, found from our own executable (argv[0] is not at hand here)
  static const Runfiles* runfiles = [] {
    std::vector<char> exe(4096, '\0');
    const ssize_t n = readlink("/proc/self/exe", exe.data(), exe.size() - 1);
    const std::string argv0 = n > 0 ? std::string(exe.data(), static_cast<size_t>(n)) : "";
    std::string error;
    return Runfiles::Create(argv0, &error);
  }();
  if (runfiles == nullptr) {
    return absl::NotFoundError(absl::StrCat("cannot read runfile '", runfile_path,
                                            "': the runfiles of this binary were not found "
                                            "(run it through bazel, or beside its .runfiles)"));
  }
  const std::string path = runfiles->Rlocation(runfile_path);
  std::ifstream file(path, std::ios::binary);
  if (path.empty() || !file) {
    return absl::NotFoundError(absl::StrCat("cannot read runfile '", runfile_path, "' at '", path,
                                            "'; is it in the target's data?"));
  }
  std::ostringstream contents;
  contents << file.rdbuf();
  if (!file.good() && !file.eof()) {
    return absl::NotFoundError(absl::StrCat("error reading runfile '", path, "'"));
  }
  return contents.str();
}

MjDataPtr MakeData(const mjModel& model) {
  InstallMujocoHandlers();
  MjDataPtr data(mj_makeData(&model));
  CTXRL_CHECK(data != nullptr) << "mj_makeData failed";
  return data;
}

MjModelPtr CopyModel(const mjModel& model) {
  InstallMujocoHandlers();
  MjModelPtr copy(mj_copyModel(nullptr, &model));
  CTXRL_CHECK(copy != nullptr) << "mj_copyModel failed";
  return copy;
}

MjModelPtr WithGravityAndGearScale(const mjModel& model, double gravity, double gear_scale) {
  MjModelPtr edited = CopyModel(model);
  edited->opt.gravity[0] = 0.0;
  edited->opt.gravity[1] = 0.0;
  edited->opt.gravity[2] = -gravity;
  for (int i = 0; i < edited->nu; ++i) edited->actuator_gear[6 * i] *= gear_scale;  // (nu x 6)
  MjDataPtr scratch = MakeData(*edited);
  mj_setConst(edited.get(), scratch.get());
  return edited;
}

WarningCounts WarningCounts::Of(const mjData& data) {
  WarningCounts counts;
  for (int i = 0; i < mjNWARNING; ++i) counts.number[i] = data.warning[i].number;
  return counts;
}

bool IsSimulationFailure(int warning) {
  switch (warning) {
    case mjWARN_BADQPOS:
    case mjWARN_BADQVEL:
    case mjWARN_BADQACC:
    case mjWARN_BADCTRL:
    case mjWARN_CONTACTFULL:
    case mjWARN_CNSTRFULL:
      return true;
    default:
      return false;
  }
}

absl::Status CheckSimulatorHealth(const mjData& data, WarningCounts& seen) {
  // prefer a counter that went up (the cause) over one a reset zeroed
  int failed = -1;
  for (int i = 0; i < mjNWARNING; ++i) {
    if (!IsSimulationFailure(i) || data.warning[i].number == seen.number[i]) continue;
    if (failed < 0 || data.warning[i].number > seen.number[i]) failed = i;
    if (data.warning[i].number > seen.number[i]) break;
  }
  seen = WarningCounts::Of(data);
  if (failed < 0) return absl::OkStatus();
  return absl::InternalError(absl::StrCat(
      "MuJoCo simulation failed: ", mju_warningText(failed, data.warning[failed].lastinfo),
      " (warning counted ", data.warning[failed].number, " time(s); simulation time now ",
      data.time, " s, MuJoCo has reset the state); the episode is over, call Reset"));
}

absl::Status CheckStateIsFinite(const mjModel& model, const mjData& data) {
  // same test as MuJoCo's mj_checkPos / mj_checkVel
  for (int i = 0; i < model.nq; ++i) {
    if (mju_isBad(data.qpos[i])) {
      return absl::InternalError(absl::StrCat("MuJoCo simulation failed: qpos[", i,
                                              "] = ", data.qpos[i], " is not finite or above ",
                                              mjMAXVAL, " at time ", data.time, " s"));
    }
  }
  for (int i = 0; i < model.nv; ++i) {
    if (mju_isBad(data.qvel[i])) {
      return absl::InternalError(absl::StrCat("MuJoCo simulation failed: qvel[", i,
                                              "] = ", data.qvel[i], " is not finite or above ",
                                              mjMAXVAL, " at time ", data.time, " s"));
    }
  }
  return absl::OkStatus();
}

}  // namespace ctxrl::envs::mujoco
