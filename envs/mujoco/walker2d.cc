#include "envs/mujoco/walker2d.h"

#include <memory>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "envs/env.h"
#include "envs/mujoco/planar_runner.h"
#include "envs/registry.h"

namespace ctxrl::envs::mujoco {

bool Walker2dIsHealthy(double z, double angle) {
  return 0.8 < z && z < 2.0 && -1.0 < angle && angle < 1.0;
}

PlanarRunnerBody Walker2dBody() {
  return {"walker2d", 6, [](absl::Span<const double> qpos, absl::Span<const double> qvel) {
            return Walker2dIsHealthy(qpos[1], qpos[2]);
          }};
}

absl::StatusOr<std::unique_ptr<Env>> MakeWalker2d() {
  return MakePlanarRunner(Walker2dBody(), kWalker2dRunfile);
}

CTXRL_REGISTER_ENV("walker2d", [] { return MakeWalker2d(); });

}  // namespace ctxrl::envs::mujoco
