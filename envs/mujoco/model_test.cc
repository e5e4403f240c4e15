#include "envs/mujoco/model.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <limits>
#include <string>

#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl::envs::mujoco {
namespace {

using ::ctxrl::testing::IsOk;
using ::ctxrl::testing::StatusIs;
using ::testing::_;
using ::testing::HasSubstr;

// A 1 kg block on a slide joint along x, pushed by a motor of the given gear.
std::string SliderXml(const std::string& gear) {
  return "<mujoco><option timestep='0.01'/><worldbody><body name='block'>"
         "<joint name='x' type='slide' axis='1 0 0'/>"
         "<geom type='box' size='0.1 0.1 0.1' mass='1'/></body></worldbody>"
         "<actuator><motor joint='x' gear='" +
         gear + "'/></actuator></mujoco>";
}

TEST(LoadModelTest, CompilesAModelFromText) {
  ASSERT_OK_AND_ASSIGN(MjModelPtr model, LoadModelFromString(SliderXml("1")));
  EXPECT_EQ(model->nq, 1);
  EXPECT_EQ(model->nu, 1);
  EXPECT_DOUBLE_EQ(model->opt.timestep, 0.01);
  EXPECT_DOUBLE_EQ(model->body_mass[1], 1.0);
}

TEST(LoadModelTest, ReportsMujocosCompilerMessage) {
  EXPECT_THAT(LoadModelFromString("<mujoco><worldbody><geom sizee='1'/></worldbody></mujoco>"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("sizee")));
  EXPECT_THAT(LoadModelFromString("not xml at all"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("cannot compile")));
}

TEST(LoadModelTest, MissingFileIsInvalidArgumentNamingThePath) {
  EXPECT_THAT(LoadModelFromFile("/nonexistent/model.xml"),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("/nonexistent/model.xml")));
}

TEST(ReadRunfileTest, ReadsADataDependency) {
  ASSERT_OK_AND_ASSIGN(std::string xml, ReadRunfile("ctxrl/envs/mujoco/cartpole.xml"));
  EXPECT_THAT(xml, HasSubstr("<mujoco model=\"cartpole\">"));
  EXPECT_THAT(LoadModelFromString(xml), IsOk());
}

TEST(ReadRunfileTest, MissingRunfileIsNotFound) {
  EXPECT_THAT(ReadRunfile("ctxrl/envs/mujoco/no_such.xml"),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("no_such.xml")));
}

TEST(CopyModelTest, CopyIsIndependent) {
  ASSERT_OK_AND_ASSIGN(MjModelPtr model, LoadModelFromString(SliderXml("1")));
  MjModelPtr copy = CopyModel(*model);
  copy->actuator_gear[0] = 7.0;
  EXPECT_DOUBLE_EQ(model->actuator_gear[0], 1.0);
  EXPECT_DOUBLE_EQ(copy->actuator_gear[0], 7.0);
}

// The slider's motor of gear 2, scaled by 1.5, pushes the 1 kg block at 3 m/s^2 per unit
// control; gravity becomes (0, 0, -4.91); the model it was copied from keeps its own values.
TEST(WithGravityAndGearScaleTest, EditsACopyAndItsDerivedConstants) {
  ASSERT_OK_AND_ASSIGN(MjModelPtr base, LoadModelFromString(SliderXml("2")));
  MjModelPtr edited = WithGravityAndGearScale(*base, 4.91, 1.5);
  EXPECT_EQ(edited->opt.gravity[0], 0.0);
  EXPECT_EQ(edited->opt.gravity[1], 0.0);
  EXPECT_EQ(edited->opt.gravity[2], -4.91);
  EXPECT_EQ(edited->actuator_gear[0], 3.0);
  EXPECT_EQ(base->actuator_gear[0], 2.0);
  EXPECT_DOUBLE_EQ(base->opt.gravity[2], -9.81);
  // actuator_acc0 (the acceleration of a unit control) follows the edited gear
  EXPECT_NEAR(edited->actuator_acc0[0], 3.0, 1e-9);
  EXPECT_NEAR(base->actuator_acc0[0], 2.0, 1e-9);
  MjDataPtr data = MakeData(*edited);
  data->ctrl[0] = 1.0;
  mj_forward(edited.get(), data.get());
  EXPECT_NEAR(data->qacc[0], 3.0, 1e-9);
}

TEST(CheckSimulatorHealthTest, HealthyStepsPass) {
  ASSERT_OK_AND_ASSIGN(MjModelPtr model, LoadModelFromString(SliderXml("1")));
  MjDataPtr data = MakeData(*model);
  WarningCounts seen = WarningCounts::Of(*data);
  data->ctrl[0] = 1.0;
  for (int i = 0; i < 100; ++i) {
    mj_step(model.get(), data.get());
    ASSERT_THAT(CheckSimulatorHealth(*data, seen), IsOk());
  }
  // F = m a: 1 N on 1 kg for 1 s (semi-implicit Euler) gives 1 m/s
  EXPECT_NEAR(data->qvel[0], 1.0, 1e-9);
}

TEST(CheckSimulatorHealthTest, NanPositionBecomesInternalErrorNotASilentReset) {
  ASSERT_OK_AND_ASSIGN(MjModelPtr model, LoadModelFromString(SliderXml("1")));
  MjDataPtr data = MakeData(*model);
  WarningCounts seen = WarningCounts::Of(*data);
  for (int i = 0; i < 10; ++i) mj_step(model.get(), data.get());
  ASSERT_THAT(CheckSimulatorHealth(*data, seen), IsOk());
  data->qpos[0] = std::numeric_limits<double>::quiet_NaN();
  mj_step(model.get(), data.get());
  // the premise: MuJoCo reset the state (time back to 0) and only counted a warning
  EXPECT_EQ(data->warning[mjWARN_BADQPOS].number, 1);
  EXPECT_LT(data->time, 0.05);
  EXPECT_THAT(CheckSimulatorHealth(*data, seen),
              StatusIs(absl::StatusCode::kInternal, HasSubstr("QPOS")));
  // the error is reported once; the counters are now seen
  EXPECT_THAT(CheckSimulatorHealth(*data, seen), IsOk());
}

TEST(CheckSimulatorHealthTest, HugeAccelerationBecomesInternalError) {
  ASSERT_OK_AND_ASSIGN(MjModelPtr model, LoadModelFromString(SliderXml("1e30")));
  MjDataPtr data = MakeData(*model);
  WarningCounts seen = WarningCounts::Of(*data);
  data->ctrl[0] = 1.0;
  absl::Status status;
  for (int i = 0; i < 5 && status.ok(); ++i) {
    mj_step(model.get(), data.get());
    status = CheckSimulatorHealth(*data, seen);
  }
  EXPECT_THAT(status, StatusIs(absl::StatusCode::kInternal, HasSubstr("MuJoCo simulation")));
}

TEST(CheckStateIsFiniteTest, FlagsNanInfAndHugeValues) {
  ASSERT_OK_AND_ASSIGN(MjModelPtr model, LoadModelFromString(SliderXml("1")));
  MjDataPtr data = MakeData(*model);
  data->qpos[0] = 3.0;
  data->qvel[0] = -2.0;
  EXPECT_THAT(CheckStateIsFinite(*model, *data), IsOk());
  data->qvel[0] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(CheckStateIsFinite(*model, *data),
              StatusIs(absl::StatusCode::kInternal, HasSubstr("qvel[0]")));
  data->qvel[0] = 0.0;
  data->qpos[0] = 2e10;  // above mjMAXVAL = 1e10
  EXPECT_THAT(CheckStateIsFinite(*model, *data),
              StatusIs(absl::StatusCode::kInternal, HasSubstr("qpos[0]")));
  data->qpos[0] = -std::numeric_limits<double>::infinity();
  EXPECT_THAT(CheckStateIsFinite(*model, *data), StatusIs(absl::StatusCode::kInternal, _));
}

TEST(CheckSimulatorHealthTest, OnlyFailureWarningsAreErrors) {
  EXPECT_TRUE(IsSimulationFailure(mjWARN_BADQACC));
  EXPECT_TRUE(IsSimulationFailure(mjWARN_BADQPOS));
  EXPECT_TRUE(IsSimulationFailure(mjWARN_BADQVEL));
  EXPECT_TRUE(IsSimulationFailure(mjWARN_BADCTRL));
  EXPECT_FALSE(IsSimulationFailure(mjWARN_INERTIA));
  EXPECT_FALSE(IsSimulationFailure(mjWARN_VGEOMFULL));
}

TEST(MujocoHandlersTest, ErrorAbortsWithTheMessageOnStderr) {
  EXPECT_DEATH(
      {
        InstallMujocoHandlers();
        mju_error("deliberate test error");
      },
      "MuJoCo error: deliberate test error");
}

TEST(MujocoHandlersTest, WarningGoesToStderr) {
  InstallMujocoHandlers();
  ::testing::internal::CaptureStderr();
  mju_warning("deliberate test warning");
  EXPECT_THAT(::testing::internal::GetCapturedStderr(),
              HasSubstr("MuJoCo warning: deliberate test warning"));
}

}  // namespace
}  // namespace ctxrl::envs::mujoco
