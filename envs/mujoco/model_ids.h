// Test helper for the MuJoCo env tests: the id of a named element of a compiled model.
#ifndef CTXRL_ENVS_MUJOCO_MODEL_IDS_H_
#define CTXRL_ENVS_MUJOCO_MODEL_IDS_H_

#include <mujoco/mujoco.h>

#include "base/check.h"

namespace ctxrl::envs::mujoco {

// The id of the element `name` of `type` in `m`; a missing name is a test's own error.
inline int Id(const mjModel& m, mjtObj type, const char* name) {
  const int id = mj_name2id(&m, type, name);
  CTXRL_CHECK_GE(id, 0) << "no " << mju_type2Str(type) << " named " << name;
  return id;
}

}  // namespace ctxrl::envs::mujoco

#endif  // CTXRL_ENVS_MUJOCO_MODEL_IDS_H_
