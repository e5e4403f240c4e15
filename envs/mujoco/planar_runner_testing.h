// Test helpers for the planar runners (planar_runner.h): an env from its runfile, and a state
// held in the air.
#ifndef CTXRL_ENVS_MUJOCO_PLANAR_RUNNER_TESTING_H_
#define CTXRL_ENVS_MUJOCO_PLANAR_RUNNER_TESTING_H_

#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <utility>

#include "absl/status/statusor.h"
#include "base/check.h"
#include "envs/mujoco/planar_runner.h"

namespace ctxrl::envs::mujoco {

// The env of `body` on the MJCF at `runfile`; a failure is the test's own error.
inline std::unique_ptr<PlanarRunnerEnv> MakeRunnerOrDie(const PlanarRunnerBody& body,
                                                        const std::string& runfile) {
  absl::StatusOr<std::unique_ptr<PlanarRunnerEnv>> env = MakePlanarRunner(body, runfile);
  CTXRL_CHECK(env.ok()) << env.status().ToString();
  return *std::move(env);
}

// Holds the runner in the air (torso at `height`, leaning `angle` rad, every joint at 0: the
// feet clear the floor for height > 1.25 - 0.04), translating forward at `speed` as a rigid body,
// and recomputes the derived quantities as a Reset would. REQUIRES: Reset has been called.
inline void PlaceInTheAir(PlanarRunnerEnv& env, double height, double angle, double speed) {
  mjData& d = env.mutable_data();
  for (int i = 0; i < env.model().nq; ++i) d.qpos[i] = d.qvel[i] = 0.0;
  d.qpos[1] = height;
  d.qpos[2] = angle;
  d.qvel[0] = speed;
  mj_forward(&env.model(), &d);
}

}  // namespace ctxrl::envs::mujoco

#endif  // CTXRL_ENVS_MUJOCO_PLANAR_RUNNER_TESTING_H_
