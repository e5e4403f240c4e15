#include "envs/mujoco/hopper.h"

#include <algorithm>
#include <memory>

#include "absl/status/statusor.h"
#include "absl/types/span.h"
#include "base/check.h"
#include "envs/env.h"
#include "envs/mujoco/planar_runner.h"
#include "envs/registry.h"

namespace ctxrl::envs::mujoco {

bool HopperIsHealthy(absl::Span<const double> qpos, absl::Span<const double> qvel) {
  CTXRL_CHECK_EQ(qpos.size(), 6u);
  CTXRL_CHECK_EQ(qvel.size(), 6u);
  // Gymnasium's state_vector()[2:]: the state without rootx and rootz
  auto in_range = [](double x) { return -100.0 < x && x < 100.0; };
  const bool state = std::all_of(qpos.begin() + 2, qpos.end(), in_range) &&
                     std::all_of(qvel.begin(), qvel.end(), in_range);
  return state && qpos[1] > 0.7 && -0.2 < qpos[2] && qpos[2] < 0.2;
}

PlanarRunnerBody HopperBody() { return {"hopper", 3, &HopperIsHealthy}; }

absl::StatusOr<std::unique_ptr<Env>> MakeHopper() {
  return MakePlanarRunner(HopperBody(), kHopperRunfile);
}

CTXRL_REGISTER_ENV("hopper", [] { return MakeHopper(); });

}  // namespace ctxrl::envs::mujoco
