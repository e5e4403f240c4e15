// hopper's own numbers (hopper.h): its model and its healthy test. What it shares with walker2d
// is tested on both in planar_runner_test.cc.
#include "envs/mujoco/hopper.h"

#include <mujoco/mujoco.h>

#include <array>
#include <memory>

#include "base/status_matchers.h"
#include "envs/env.h"
#include "envs/mujoco/model.h"
#include "envs/mujoco/model_ids.h"
#include "envs/mujoco/planar_runner.h"
#include "envs/mujoco/planar_runner_testing.h"
#include "gtest/gtest.h"

namespace ctxrl::envs::mujoco {
namespace {

using ::ctxrl::testing::IsOk;

constexpr double kPi = 3.14159265358979323846;

std::unique_ptr<PlanarRunnerEnv> MakeEnv() { return MakeRunnerOrDie(HopperBody(), kHopperRunfile); }

// The mass of a capsule of radius r and half-length h at density 1000.
double CapsuleMass(double r, double h) { return 1000 * kPi * r * r * (2 * h + 4 * r / 3); }

// By hand from the capsules: torso r 0.05, h 0.2 -> 3.665 kg; thigh 0.05, 0.225 -> 4.058; leg
// 0.04, 0.25 -> 2.781; foot 0.06, 0.195 -> 5.316; 15.82 kg in all.
const double kTotalMass = CapsuleMass(0.05, 0.2) + CapsuleMass(0.05, 0.225) +
                          CapsuleMass(0.04, 0.25) + CapsuleMass(0.06, 0.195);

void ExpectTheHandComputedMasses(const mjModel& m) {
  EXPECT_NEAR(m.body_mass[Id(m, mjOBJ_BODY, "torso")], 3.665, 5e-4);
  EXPECT_NEAR(m.body_mass[Id(m, mjOBJ_BODY, "thigh")], 4.058, 5e-4);
  EXPECT_NEAR(m.body_mass[Id(m, mjOBJ_BODY, "leg")], 2.781, 5e-4);
  EXPECT_NEAR(m.body_mass[Id(m, mjOBJ_BODY, "foot")], 5.316, 5e-4);
  double total = 0;
  for (int b = 0; b < m.nbody; ++b) total += m.body_mass[b];
  EXPECT_NEAR(total, 15.82, 5e-3);
  EXPECT_NEAR(total, kTotalMass, 1e-9);
}

// Gymnasium's hopper numbers (docs/environments.md, "Hopper").
TEST(HopperTest, PhysicsConstantsOfTheModel) {
  auto env = MakeEnv();
  const mjModel& m = env->context_model();
  ExpectTheHandComputedMasses(m);
  for (const char* geom : {"torso_geom", "thigh_geom", "leg_geom"}) {
    EXPECT_DOUBLE_EQ(m.geom_friction[3 * Id(m, mjOBJ_GEOM, geom)], 0.9) << geom;
  }
  EXPECT_DOUBLE_EQ(m.geom_friction[3 * Id(m, mjOBJ_GEOM, "foot_geom")], 2.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(m.actuator_gear[6 * i], 200.0) << i;
    EXPECT_EQ(m.dof_damping[3 + i], 1.0) << i;
    EXPECT_EQ(m.dof_armature[3 + i], 1.0) << i;
    EXPECT_TRUE(m.jnt_limited[3 + i]) << i;
  }
  for (int j = 0; j < 3; ++j) EXPECT_EQ(m.dof_armature[j], 0.0);
  // every geom collides with every other one; the bodies' contacts are frictionless among
  // themselves (condim 1) and soft; the floor's condim 3 gives their floor contacts friction
  for (int g = 0; g < m.ngeom; ++g) {
    EXPECT_EQ(m.geom_contype[g], 1) << g;
    EXPECT_EQ(m.geom_conaffinity[g], 1) << g;
    if (g == Id(m, mjOBJ_GEOM, "floor")) {
      EXPECT_EQ(m.geom_condim[g], 3);
      continue;
    }
    EXPECT_EQ(m.geom_condim[g], 1) << g;
    EXPECT_DOUBLE_EQ(m.geom_margin[g], 0.001) << g;
    EXPECT_DOUBLE_EQ(m.geom_solref[mjNREF * g], 0.02) << g;
    EXPECT_DOUBLE_EQ(m.geom_solref[mjNREF * g + 1], 1.0) << g;
    EXPECT_DOUBLE_EQ(m.geom_solimp[mjNIMP * g], 0.8) << g;
    EXPECT_DOUBLE_EQ(m.geom_solimp[mjNIMP * g + 2], 0.01) << g;
  }
  // in the reference pose the foot's lowest points are 0.04 m above the floor (foot body at
  // z = 1.25 - 0.2 - 0.7 - 0.35 = 0, its horizontal capsule of radius 0.06 0.1 m above that), and
  // it reaches from 0.13 m behind the ankle (x = 0) to 0.26 m in front of it
  MjDataPtr d = MakeData(m);
  mj_kinematics(&m, d.get());
  const int foot = Id(m, mjOBJ_GEOM, "foot_geom");
  EXPECT_NEAR(d->geom_xpos[3 * foot + 2] - m.geom_size[3 * foot], 0.04, 1e-12);
  EXPECT_NEAR(d->geom_xpos[3 * foot + 0] - m.geom_size[3 * foot + 1], -0.13, 1e-12);
  EXPECT_NEAR(d->geom_xpos[3 * foot + 0] + m.geom_size[3 * foot + 1], 0.26, 1e-12);
  EXPECT_NEAR(d->xanchor[3 * Id(m, mjOBJ_JOINT, "foot_joint") + 0], 0.0, 1e-12);
  EXPECT_NEAR(d->xanchor[3 * Id(m, mjOBJ_JOINT, "foot_joint") + 2], 0.1, 1e-12);
}

// The contexts leave the masses alone (no recompile) and scale what they act through: at rest
// the generalised gravity force on rootz (a vertical slide carrying the whole hopper) is the
// total weight, 15.82 kg x g, and a full control gives 200 x strength N m at each joint.
TEST(HopperTest, MassesWeightAndTorquesAtTwoContexts) {
  auto env = MakeEnv();
  struct Case {
    double gravity, strength;
  };
  for (const Case& c : {Case{4.91, 0.5}, Case{14.71, 1.5}}) {
    SCOPED_TRACE(::testing::Message() << "gravity " << c.gravity << " strength " << c.strength);
    ASSERT_THAT(
        env->SetContext(Context{{{"gravity", c.gravity}, {"actuator_strength", c.strength}}}),
        IsOk());
    ASSERT_THAT(env->Reset(0), IsOk());
    const mjModel& m = env->model();
    ExpectTheHandComputedMasses(m);
    PlaceInTheAir(*env, 1.5, 0.0, 0.0);
    mjData& d = env->mutable_data();
    EXPECT_NEAR(d.qfrc_bias[1], kTotalMass * c.gravity, 1e-9);
    for (int i = 0; i < 3; ++i) d.ctrl[i] = 1.0;
    mj_forward(&m, &d);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(d.qfrc_actuator[3 + i], 200.0 * c.strength, 1e-9) << i;
    }
  }
}

TEST(HopperTest, HealthyIsGymnasiumsStateHeightAndAngleRanges) {
  using State = std::array<double, 6>;
  auto healthy = [](const State& qpos, const State& qvel) {
    return HopperIsHealthy(qpos, qvel);
  };
  const State pose = {0, 1.25, 0, 0, 0, 0};
  const State rest = {0, 0, 0, 0, 0, 0};
  EXPECT_TRUE(healthy(pose, rest));
  // height: above 0.7 (strict), no upper limit; rootz is not part of the state range
  EXPECT_TRUE(healthy({0, 0.7 + 1e-9, 0, 0, 0, 0}, rest));
  EXPECT_FALSE(healthy({0, 0.7, 0, 0, 0, 0}, rest));
  EXPECT_TRUE(healthy({0, 150, 0, 0, 0, 0}, rest));
  // angle: in (-0.2, 0.2)
  EXPECT_TRUE(healthy({0, 1.25, 0.2 - 1e-9, 0, 0, 0}, rest));
  EXPECT_TRUE(healthy({0, 1.25, -0.2 + 1e-9, 0, 0, 0}, rest));
  EXPECT_FALSE(healthy({0, 1.25, 0.2, 0, 0, 0}, rest));
  EXPECT_FALSE(healthy({0, 1.25, -0.2, 0, 0, 0}, rest));
  // rootx is not part of the state range either
  EXPECT_TRUE(healthy({1000, 1.25, 0, 0, 0, 0}, rest));
  // the joint angles and every velocity, the forward speed included: in (-100, 100)
  EXPECT_FALSE(healthy({0, 1.25, 0, 100, 0, 0}, rest));
  EXPECT_FALSE(healthy({0, 1.25, 0, 0, 0, -100}, rest));
  EXPECT_TRUE(healthy(pose, {100 - 1e-9, 0, 0, 0, 0, 0}));
  EXPECT_FALSE(healthy(pose, {100, 0, 0, 0, 0, 0}));
  EXPECT_FALSE(healthy(pose, {0, -100, 0, 0, 0, 0}));
  EXPECT_FALSE(healthy(pose, {0, 0, 0, 0, 0, 100}));
}

}  // namespace
}  // namespace ctxrl::envs::mujoco
