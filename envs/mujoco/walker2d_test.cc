// walker2d's own numbers (walker2d.h): its model and its healthy test. What it shares with
// hopper is tested on both in planar_runner_test.cc.
#include "envs/mujoco/walker2d.h"

#include <mujoco/mujoco.h>

#include <memory>
#include <string>

#include "envs/mujoco/model.h"
#include "envs/mujoco/model_ids.h"
#include "envs/mujoco/planar_runner.h"
#include "envs/mujoco/planar_runner_testing.h"
#include "gtest/gtest.h"

namespace ctxrl::envs::mujoco {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::unique_ptr<PlanarRunnerEnv> MakeEnv() {
  return MakeRunnerOrDie(Walker2dBody(), kWalker2dRunfile);
}

// The mass of a capsule of radius r and half-length h at density 1000.
double CapsuleMass(double r, double h) { return 1000 * kPi * r * r * (2 * h + 4 * r / 3); }

// Gymnasium's walker2d_v5 numbers; masses by hand from the capsules at density 1000: torso
// r 0.05, h 0.2 -> 3.665 kg; thigh 0.05, 0.225 -> 4.058; leg 0.04, 0.25 -> 2.781; foot 0.06,
// 0.1 -> 3.167; 23.68 kg in all.
TEST(Walker2dTest, PhysicsConstantsOfTheModel) {
  auto env = MakeEnv();
  const mjModel& m = env->context_model();
  double total = 0;
  for (int b = 0; b < m.nbody; ++b) total += m.body_mass[b];
  EXPECT_NEAR(total, 23.68, 5e-3);
  EXPECT_NEAR(total,
              CapsuleMass(0.05, 0.2) +
                  2 * (CapsuleMass(0.05, 0.225) + CapsuleMass(0.04, 0.25) + CapsuleMass(0.06, 0.1)),
              1e-9);
  for (const char* side : {"", "_left"}) {
    const std::string thigh = std::string("thigh") + side, leg = std::string("leg") + side,
                      foot = std::string("foot") + side;
    EXPECT_NEAR(m.body_mass[Id(m, mjOBJ_BODY, thigh.c_str())], 4.058, 5e-4);
    EXPECT_NEAR(m.body_mass[Id(m, mjOBJ_BODY, leg.c_str())], 2.781, 5e-4);
    EXPECT_NEAR(m.body_mass[Id(m, mjOBJ_BODY, foot.c_str())], 3.167, 5e-4);
    EXPECT_DOUBLE_EQ(m.geom_friction[3 * Id(m, mjOBJ_GEOM, (foot + "_geom").c_str())], 1.9);
    EXPECT_DOUBLE_EQ(m.geom_friction[3 * Id(m, mjOBJ_GEOM, (thigh + "_geom").c_str())], 0.9);
  }
  EXPECT_NEAR(m.body_mass[Id(m, mjOBJ_BODY, "torso")], 3.665, 5e-4);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(m.actuator_gear[6 * i], 100.0) << i;
    EXPECT_EQ(m.dof_damping[3 + i], 0.1) << i;
    EXPECT_EQ(m.dof_armature[3 + i], 0.01) << i;
  }
  // the bodies collide with the floor only
  for (int g = 0; g < m.ngeom; ++g) {
    if (g == Id(m, mjOBJ_GEOM, "floor")) continue;
    EXPECT_EQ(m.geom_conaffinity[g], 0) << g;
  }
  // in the reference pose the feet's lowest points are 0.04 m above the floor: foot body at
  // z = 1.25 - 0.2 - 0.7 - 0.35 = 0, its capsule (horizontal, radius 0.06) 0.1 m above that
  MjDataPtr d = MakeData(m);
  mj_kinematics(&m, d.get());
  const int foot = Id(m, mjOBJ_GEOM, "foot_geom");
  EXPECT_NEAR(d->geom_xpos[3 * foot + 2] - m.geom_size[3 * foot], 0.04, 1e-12);
  EXPECT_NEAR(d->xpos[3 * Id(m, mjOBJ_BODY, "foot") + 0], 0.2, 1e-12);
}

TEST(Walker2dTest, HealthyIsTheOpenHeightAndAngleRanges) {
  EXPECT_TRUE(Walker2dIsHealthy(1.25, 0.0));
  EXPECT_TRUE(Walker2dIsHealthy(0.8 + 1e-9, 1.0 - 1e-9));
  EXPECT_TRUE(Walker2dIsHealthy(2.0 - 1e-9, -1.0 + 1e-9));
  EXPECT_FALSE(Walker2dIsHealthy(0.8, 0.0));
  EXPECT_FALSE(Walker2dIsHealthy(2.0, 0.0));
  EXPECT_FALSE(Walker2dIsHealthy(1.25, 1.0));
  EXPECT_FALSE(Walker2dIsHealthy(1.25, -1.0));
  EXPECT_FALSE(Walker2dIsHealthy(0.5, 0.0));
}

}  // namespace
}  // namespace ctxrl::envs::mujoco
