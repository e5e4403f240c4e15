// Env steps/s of the MuJoCo envs against raw mj_step x substeps on the same compiled
// model in the same run: BM_<Env>Step is the full Env::Step (action checks, clipping, the
// step1/step2 split, health check, reward, observation) with a Reset every 1000 steps (timing
// paused); BM_<Env>RawMjStep writes the same controls and calls mj_step `substeps` times.
// Items are control steps; overhead = RawMjStep items/s / Step items/s - 1.
//
//   bazel run -c opt //envs/mujoco:mujoco_env_benchmark
#include <mujoco/mujoco.h>

#include <memory>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "base/rng.h"
#include "benchmark/benchmark.h"
#include "envs/env.h"
#include "envs/mujoco/ball_in_cup.h"
#include "envs/mujoco/cartpole.h"
#include "envs/mujoco/cheetah.h"
#include "envs/mujoco/hopper.h"
#include "envs/mujoco/model.h"
#include "envs/mujoco/mujoco_env.h"
#include "envs/mujoco/planar_runner.h"
#include "envs/mujoco/reacher.h"
#include "envs/mujoco/walker.h"
#include "envs/mujoco/walker2d.h"

namespace ctxrl::envs::mujoco {
namespace {

constexpr int kActions = 1024;

absl::StatusOr<std::unique_ptr<MujocoEnv>> MakeByName(const std::string& name) {
  if (name == "cartpole") {
    absl::StatusOr<std::string> xml = ReadRunfile(CartpoleEnv::kRunfile);
    if (!xml.ok()) return xml.status();
    absl::StatusOr<std::unique_ptr<CartpoleEnv>> env = CartpoleEnv::Create(*xml);
    if (!env.ok()) return env.status();
    return std::unique_ptr<MujocoEnv>(std::move(*env));
  }
  if (name == "ball_in_cup") {
    absl::StatusOr<std::string> xml = ReadRunfile(BallInCupEnv::kRunfile);
    if (!xml.ok()) return xml.status();
    absl::StatusOr<std::unique_ptr<BallInCupEnv>> env = BallInCupEnv::Create(*xml);
    if (!env.ok()) return env.status();
    return std::unique_ptr<MujocoEnv>(std::move(*env));
  }
  if (name == "reacher_easy" || name == "reacher_hard") {
    absl::StatusOr<std::string> xml = ReadRunfile(ReacherEnv::kRunfile);
    if (!xml.ok()) return xml.status();
    absl::StatusOr<std::unique_ptr<ReacherEnv>> env = ReacherEnv::Create(
        *xml, name == "reacher_easy" ? ReacherVariant::kEasy : ReacherVariant::kHard);
    if (!env.ok()) return env.status();
    return std::unique_ptr<MujocoEnv>(std::move(*env));
  }
  if (name == "cheetah_run") {
    absl::StatusOr<std::string> xml = ReadRunfile(CheetahEnv::kRunfile);
    if (!xml.ok()) return xml.status();
    absl::StatusOr<std::unique_ptr<CheetahEnv>> env = CheetahEnv::Create(*xml);
    if (!env.ok()) return env.status();
    return std::unique_ptr<MujocoEnv>(std::move(*env));
  }
  if (name == "walker2d") return MakePlanarRunner(Walker2dBody(), kWalker2dRunfile);
  if (name == "hopper") return MakePlanarRunner(HopperBody(), kHopperRunfile);
  absl::StatusOr<std::string> xml = ReadRunfile(WalkerEnv::kRunfile);
  if (!xml.ok()) return xml.status();
  absl::StatusOr<std::unique_ptr<WalkerEnv>> env = WalkerEnv::Create(*xml);
  if (!env.ok()) return env.status();
  return std::unique_ptr<MujocoEnv>(std::move(*env));
}

// [kActions][action_dim], uniform in [-1, 1]
std::vector<std::vector<double>> RandomActions(int dim) {
  Rng rng(0);
  std::vector<std::vector<double>> actions(kActions, std::vector<double>(dim));
  for (auto& a : actions) {
    for (double& x : a) x = rng.Uniform(-1, 1);
  }
  return actions;
}

void EnvStep(benchmark::State& state, const std::string& name) {
  absl::StatusOr<std::unique_ptr<MujocoEnv>> made = MakeByName(name);
  if (!made.ok()) {
    state.SkipWithError(made.status().ToString().c_str());
    return;
  }
  MujocoEnv& env = **made;
  const auto actions = RandomActions(env.spec().action.dim);
  uint64_t seed = 0;
  if (!env.Reset(seed++).ok()) {
    state.SkipWithError("Reset failed");
    return;
  }
  size_t i = 0;
  for (auto _ : state) {
    absl::StatusOr<TimeStep> t = env.Step(actions[i++ % kActions]);
    if (!t.ok()) {
      state.SkipWithError(t.status().ToString().c_str());
      break;
    }
    benchmark::DoNotOptimize(t->observation.data());
    if (t->last()) {
      state.PauseTiming();
      if (!env.Reset(seed++).ok()) state.SkipWithError("Reset failed");
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["substeps"] = env.substeps();
}

void RawMjStep(benchmark::State& state, const std::string& name) {
  absl::StatusOr<std::unique_ptr<MujocoEnv>> made = MakeByName(name);
  if (!made.ok()) {
    state.SkipWithError(made.status().ToString().c_str());
    return;
  }
  MujocoEnv& env = **made;
  // episodes start from the env's own initial states (seeds 0, 1, ...) and see the same
  // actions as in EnvStep, so both benchmarks simulate the same trajectories
  uint64_t seed = 0;
  if (!env.Reset(seed++).ok()) {
    state.SkipWithError("Reset failed");
    return;
  }
  const mjModel* m = &env.model();
  MjDataPtr data = MakeData(*m);
  mjData* d = data.get();
  auto start_episode = [&] {
    mju_copy(d->qpos, env.data().qpos, m->nq);
    mju_copy(d->qvel, env.data().qvel, m->nv);
    mju_copy(d->mocap_pos, env.data().mocap_pos, 3 * m->nmocap);  // reacher's target
    d->time = 0;
    mj_forward(m, d);
  };
  start_episode();
  const int substeps = env.substeps();
  const auto actions = RandomActions(m->nu);
  size_t i = 0;
  int steps = 0;
  for (auto _ : state) {
    const std::vector<double>& a = actions[i++ % kActions];
    for (int k = 0; k < m->nu; ++k) d->ctrl[k] = a[k];
    for (int s = 0; s < substeps; ++s) mj_step(m, d);
    benchmark::DoNotOptimize(d->qpos);
    if (++steps == env.spec().max_episode_steps) {
      steps = 0;
      state.PauseTiming();
      if (!env.Reset(seed++).ok()) state.SkipWithError("Reset failed");
      start_episode();
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["substeps"] = substeps;
}

void BM_CartpoleStep(benchmark::State& state) { EnvStep(state, "cartpole"); }
void BM_CartpoleRawMjStep(benchmark::State& state) { RawMjStep(state, "cartpole"); }
void BM_BallInCupStep(benchmark::State& state) { EnvStep(state, "ball_in_cup"); }
void BM_BallInCupRawMjStep(benchmark::State& state) { RawMjStep(state, "ball_in_cup"); }
void BM_WalkerStep(benchmark::State& state) { EnvStep(state, "walker"); }
void BM_WalkerRawMjStep(benchmark::State& state) { RawMjStep(state, "walker"); }
void BM_ReacherEasyStep(benchmark::State& state) { EnvStep(state, "reacher_easy"); }
void BM_ReacherEasyRawMjStep(benchmark::State& state) { RawMjStep(state, "reacher_easy"); }
void BM_ReacherHardStep(benchmark::State& state) { EnvStep(state, "reacher_hard"); }
void BM_ReacherHardRawMjStep(benchmark::State& state) { RawMjStep(state, "reacher_hard"); }
void BM_CheetahRunStep(benchmark::State& state) { EnvStep(state, "cheetah_run"); }
void BM_CheetahRunRawMjStep(benchmark::State& state) { RawMjStep(state, "cheetah_run"); }
void BM_Walker2dStep(benchmark::State& state) { EnvStep(state, "walker2d"); }
void BM_Walker2dRawMjStep(benchmark::State& state) { RawMjStep(state, "walker2d"); }
void BM_HopperStep(benchmark::State& state) { EnvStep(state, "hopper"); }
void BM_HopperRawMjStep(benchmark::State& state) { RawMjStep(state, "hopper"); }

BENCHMARK(BM_CartpoleStep);
BENCHMARK(BM_CartpoleRawMjStep);
BENCHMARK(BM_BallInCupStep);
BENCHMARK(BM_BallInCupRawMjStep);
BENCHMARK(BM_WalkerStep);
BENCHMARK(BM_WalkerRawMjStep);
BENCHMARK(BM_ReacherEasyStep);
BENCHMARK(BM_ReacherEasyRawMjStep);
BENCHMARK(BM_ReacherHardStep);
BENCHMARK(BM_ReacherHardRawMjStep);
BENCHMARK(BM_CheetahRunStep);
BENCHMARK(BM_CheetahRunRawMjStep);
BENCHMARK(BM_Walker2dStep);
BENCHMARK(BM_Walker2dRawMjStep);
BENCHMARK(BM_HopperStep);
BENCHMARK(BM_HopperRawMjStep);

// Compiling a model for a new context (SetContext with a changed value): cartpole, ball_in_cup,
// reacher and cheetah recompile their MJCF, walker, walker2d and hopper copy and edit the compiled
// model.
void BM_SetContext(benchmark::State& state, const std::string& name, const std::string& key,
                   double a, double b) {
  absl::StatusOr<std::unique_ptr<MujocoEnv>> made = MakeByName(name);
  if (!made.ok()) {
    state.SkipWithError(made.status().ToString().c_str());
    return;
  }
  bool flip = false;
  for (auto _ : state) {
    flip = !flip;
    if (!(*made)->SetContext(Context{{{key, flip ? a : b}}}).ok()) {
      state.SkipWithError("SetContext failed");
      break;
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_SetContext, CartpoleLength, std::string("cartpole"), std::string("length"),
                  0.3, 0.85)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SetContext, BallInCupDistance, std::string("ball_in_cup"),
                  std::string("distance"), 0.24, 0.36)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SetContext, ReacherLength, std::string("reacher_easy"),
                  std::string("length"), 0.8, 1.2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SetContext, CheetahLength, std::string("cheetah_run"), std::string("length"),
                  0.8, 1.2)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_SetContext, WalkerGravity, std::string("walker"), std::string("gravity"), 4.91,
                  14.71)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace ctxrl::envs::mujoco
