#include "rl/trainer.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "base/check.h"
#include "base/file_io.h"
#include "base/progress.h"
#include "base/rng.h"
#include "base/status_macros.h"
#include "envs/context_sets.h"
#include "envs/env.h"
#include "envs/vector_env.h"
#include "results/run_printing.h"
#include "rl/acting_env.h"
#include "rl/diagnostics_csv.h"
#include "rl/evaluator.h"
#include "rl/replay_buffer.h"
#include "rl/run_state.pb.h"
#include "rl/run_state_store.h"
#include "rl/sac_agent.h"
#include "rl/trainer_config.h"
#include "tensor/gemm.h"
#include "tensor/tensor.h"

namespace ctxrl::rl {
namespace {

using Clock = std::chrono::steady_clock;

class Trainer {
 public:
  explicit Trainer(const TrainerOptions& options)
      : options_(options), schedule_(options.schedule), evaluation_(options.evaluation),
        execution_(options.execution), progress_(false, 0) {}

  absl::Status Run(results::RunResult& result);

 private:
  absl::Status Setup();
  // BeginEpisodes for the training env, and the replay buffer's episode starts.
  absl::Status BeginTrainingEpisodes(ActMode mode);
  // One vector step of the training env; stores the transitions and restarts the episodes
  // when they end.
  absl::Status TrainingStep(ActMode mode);
  // The evaluator's evaluation at `step`, and its summary into the progress log.
  absl::Status Evaluate(int64_t step, results::RunResult& result);
  void RecordCurve(int64_t step, results::RunResult& result);
  // The pieces of this run that its state holds.
  RunStateFields StateFields();
  // Writes the run's state (the next training step is `next_step`) into `store`.
  absl::Status SaveRunState(RunStateStore& store, int64_t next_step,
                            const results::RunResult& result);
  // Continues from the newest undamaged state in `store`, if any: sets `result` and
  // `*next_step` and returns true; false when there is none.
  absl::StatusOr<bool> Resume(RunStateStore& store, results::RunResult& result, int64_t* next_step);
  // The agent's diagnostics after `updates` updates, into the result and the CSV (if any); the
  // latest critic loss and alpha into the progress line.
  absl::Status RecordDiagnostics(int64_t updates, double wall_seconds, results::RunResult& result);

  TrainerOptions options_;
  const ScheduleConfig schedule_;
  const EvaluationConfig evaluation_;
  const ExecutionConfig execution_;
  ProgressBar progress_;
  std::unique_ptr<Agent> agent_;
  std::vector<envs::ContextRange> context_ranges_;
  ActingEnv train_;
  std::optional<ActingLoop> loop_;  // the agent's, with random_actions_
  std::unique_ptr<Evaluator> evaluator_;
  Rng random_actions_{0};
  Rng sampler_{0};
  double wall_offset_ = 0.0;  // seconds the run had taken before it was resumed
  std::unique_ptr<MultiContextReplayBuffer> buffer_;
  std::vector<double> episode_returns_;  // [num_envs], running
  double curve_sum_ = 0.0;
  int64_t curve_count_ = 0;
  std::string last_eval_;
  std::string last_diagnostics_;  // the latest critic loss and alpha
  std::string progress_note_;     // the progress line's note: the two above, formed on change
  std::optional<DiagnosticsCsv> diagnostics_csv_;
  Clock::time_point diagnostics_time_;  // of the previous row (or the training phase's start)
  int64_t diagnostics_update_ = 0;      // its update
};

absl::Status Trainer::Setup() {
  CTXRL_RETURN_IF_ERROR(ValidateTrainerConfig(schedule_, evaluation_, execution_));
  envs::VectorEnvOptions env_options;
  env_options.num_threads = execution_.env_threads();
  tensor::SetGemmThreads(execution_.gemm_threads());
  // training contexts: given, or num_train_envs evenly spaced instances of the training set
  std::vector<envs::Context> contexts = options_.train_contexts;
  if (contexts.empty()) {
    CTXRL_ASSIGN_OR_RETURN(std::vector<envs::Context> all,
                           envs::MakeContextSet(options_.env, envs::ContextSetKind::kTrain));
    for (int index :
         envs::numpy::EquidistantIndices(static_cast<int>(all.size()), schedule_.num_train_envs())) {
      contexts.push_back(all[index]);
    }
  }
  CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<envs::VectorEnv> train_env,
                         envs::VectorEnv::Create(options_.env, contexts, options_.seed,
                                                 /*set_stream=*/0, env_options));
  const envs::EnvSpec& spec = train_env->spec();
  const int obs_dim = spec.observation.dim;
  const int act_dim = spec.action.dim;
  // the explicit context, for the envs of the paper's Table 1 (none for others)
  absl::StatusOr<std::vector<envs::ContextRange>> ranges = envs::ContextRanges(options_.env);
  if (ranges.ok()) context_ranges_ = *std::move(ranges);

  // the agent (SAC and its method, or another agent), built for this env and these networks
  AgentEnvironment environment;
  environment.env = options_.env;
  environment.observation_dim = obs_dim;
  environment.action_dim = act_dim;
  environment.context = context_ranges_;
  environment.seed = options_.seed;
  environment.compiled_updates = execution_.compiled_updates();
  environment.action_minimum = spec.action.minimum;
  environment.action_maximum = spec.action.maximum;
  const AgentFactory make_agent =
      options_.make_agent ? options_.make_agent : SacAgentFactory(options_.sac, options_.make_method);
  CTXRL_ASSIGN_OR_RETURN(agent_, make_agent(environment));
  train_ = MakeActingEnv(std::move(train_env), agent_->window(), context_ranges_);
  loop_.emplace(agent_.get(), &random_actions_, schedule_.context_warm_up());

  // the evaluation envs (rl/evaluator.h): seeded apart from the training ones
  EvaluatorOptions eval_options;
  eval_options.env = options_.env;
  eval_options.schedule = schedule_;
  eval_options.evaluation = evaluation_;
  eval_options.run_seed = options_.seed;
  eval_options.train_contexts = options_.train_contexts;
  eval_options.evaluate_eval_sets = options_.evaluate_eval_sets;
  eval_options.context_ranges = context_ranges_;
  eval_options.env_options = env_options;
  CTXRL_ASSIGN_OR_RETURN(evaluator_, Evaluator::Create(eval_options, agent_.get()));

  const int n = train_.env->num_envs();
  const int window = agent_->window();
  ReplayBufferOptions buffer_options;
  buffer_options.num_contexts = n;
  buffer_options.capacity_per_context = schedule_.buffer_capacity() / n;
  buffer_options.observation_dim = obs_dim;
  buffer_options.action_dim = act_dim;
  buffer_options.window = window;
  for (int i = 0; i < n && !context_ranges_.empty(); ++i) {
    buffer_options.contexts.push_back(
        envs::ContextVector(context_ranges_, train_.env->contexts()[i]));
  }
  const int64_t episode_slots = spec.max_episode_steps + window;
  if (buffer_options.capacity_per_context < 2 * episode_slots) {
    return absl::InvalidArgumentError(absl::StrCat(
        "schedule.buffer_capacity = ", schedule_.buffer_capacity(), " gives ",
        buffer_options.capacity_per_context, " slots per context; expected >= ", 2 * episode_slots,
        " (two episodes of ", options_.env, ")"));
  }
  absl::StatusOr<std::unique_ptr<MultiContextReplayBuffer>> buffer =
      MultiContextReplayBuffer::Create(buffer_options);
  if (!buffer.ok()) {
    return absl::Status(buffer.status().code(),
                        absl::StrCat("schedule.buffer_capacity = ", schedule_.buffer_capacity(),
                                     ": ", buffer.status().message()));
  }
  buffer_ = std::move(*buffer);

  random_actions_ = Rng(options_.seed, 3);
  sampler_ = Rng(options_.seed, 4);
  episode_returns_.assign(n, 0.0);
  return absl::OkStatus();
}

absl::Status Trainer::BeginTrainingEpisodes(ActMode mode) {
  CTXRL_RETURN_IF_ERROR(
      loop_->BeginEpisodes(train_, mode, [&](int) { return train_.env->Reset(); }));
  for (int i = 0; i < train_.env->num_envs(); ++i) {
    if (train_.windows->window() > 0 && schedule_.context_warm_up()) {
      buffer_->StartEpisode(i, train_.windows->Views(i));
    } else {
      buffer_->StartEpisode(i, train_.env->timestep().observation(i));
    }
  }
  return absl::OkStatus();
}

absl::Status Trainer::TrainingStep(ActMode mode) {
  CTXRL_RETURN_IF_ERROR(
      loop_->Step(train_, mode, [&](int i, const TransitionView& transition, bool truncated) {
        TransitionView stored = transition;
        stored.discount =
            StoredDiscount(transition.discount, truncated, schedule_.terminal_on_truncation());
        buffer_->Add(i, stored);
        episode_returns_[i] += transition.reward;
      }));
  if (train_.env->timestep().last()) {
    for (double& episode_return : episode_returns_) {
      curve_sum_ += episode_return;
      ++curve_count_;
      episode_return = 0.0;
    }
    CTXRL_RETURN_IF_ERROR(BeginTrainingEpisodes(mode));
  }
  return absl::OkStatus();
}

void Trainer::RecordCurve(int64_t step, results::RunResult& result) {
  if (curve_count_ == 0) return;
  results::LearningCurvePoint* point = result.add_learning_curve();
  point->set_step(step);
  point->set_mean_episode_return(curve_sum_ / static_cast<double>(curve_count_));
  curve_sum_ = 0.0;
  curve_count_ = 0;
}

absl::Status Trainer::Evaluate(int64_t step, results::RunResult& result) {
  CTXRL_RETURN_IF_ERROR(evaluator_->Evaluate(step, result));
  last_eval_ = results::EvaluationSummary(result.evaluations(result.evaluations_size() - 1));
  progress_note_ = absl::StrCat(last_eval_, last_diagnostics_);
  progress_.Log(absl::StrCat("evaluation ", last_eval_));
  return absl::OkStatus();
}

absl::Status Trainer::RecordDiagnostics(int64_t updates, double wall_seconds,
                                        results::RunResult& result) {
  const std::vector<Diagnostic> values = agent_->LastDiagnostics();
  results::TrainingDiagnostics& diagnostics = *result.mutable_diagnostics();
  if (diagnostics.names().empty()) {
    for (const Diagnostic& d : values) diagnostics.add_names(d.name);
  }
  CTXRL_CHECK(diagnostics.names_size() == static_cast<int>(values.size()))
      << "agent " << agent_->name() << " reported " << values.size() << " diagnostics, the run "
      << diagnostics.names_size() << " before";
  diagnostics.add_updates(updates);
  for (const Diagnostic& d : values) diagnostics.add_values(d.value);
  last_diagnostics_.clear();
  for (const Diagnostic& d : values) {
    if (d.name == "critic_loss") absl::StrAppendFormat(&last_diagnostics_, " critic %.3g", d.value);
    if (d.name == "alpha") absl::StrAppendFormat(&last_diagnostics_, " alpha %.3g", d.value);
  }
  progress_note_ = absl::StrCat(last_eval_, last_diagnostics_);
  if (!diagnostics_csv_.has_value()) return absl::OkStatus();
  const Clock::time_point now = Clock::now();
  const double seconds = std::chrono::duration<double>(now - diagnostics_time_).count();
  const double updates_done = static_cast<double>(updates - diagnostics_update_);
  DiagnosticsTiming timing;
  timing.update = updates;
  timing.vector_step = schedule_.learning_starts() + updates;
  timing.wall_seconds = wall_seconds;
  timing.updates_per_second = seconds > 0 ? updates_done / seconds : 0.0;
  timing.env_steps_per_second =
      seconds > 0 ? updates_done * static_cast<double>(train_.env->num_envs()) / seconds : 0.0;
  diagnostics_time_ = now;
  diagnostics_update_ = updates;
  return diagnostics_csv_->Append(timing, values);
}

RunStateFields Trainer::StateFields() {
  RunStateFields fields;
  fields.agent = agent_.get();
  fields.replay = buffer_.get();
  fields.train = &train_;
  fields.evaluation_episodes_started = evaluator_->mutable_episodes_started();
  fields.sampler = &sampler_;
  fields.random_actions = &random_actions_;
  fields.episode_returns = &episode_returns_;
  fields.curve_sum = &curve_sum_;
  fields.curve_count = &curve_count_;
  return fields;
}

absl::Status Trainer::SaveRunState(RunStateStore& store, int64_t next_step,
                                   const results::RunResult& result) {
  const Clock::time_point start = Clock::now();
  CTXRL_ASSIGN_OR_RETURN(const RunState state, CaptureRunState(StateFields(), next_step, result));
  CTXRL_ASSIGN_OR_RETURN(const size_t bytes, store.Save(state));
  progress_.Log(absl::StrFormat("run state: %.1f MB saved in %.2f s",
                                static_cast<double>(bytes) / 1e6,
                                std::chrono::duration<double>(Clock::now() - start).count()));
  return absl::OkStatus();
}

absl::StatusOr<bool> Trainer::Resume(RunStateStore& store, results::RunResult& result,
                                     int64_t* next_step) {
  CTXRL_ASSIGN_OR_RETURN(std::optional<StoredRunState> stored, store.LoadNewest(
      RunKey(result), options_.config_key ? options_.config_key : ConfigKey(&WithoutExecutionBlock)));
  if (!stored.has_value()) return false;
  const absl::Status restored = RestoreRunState(stored->state, StateFields());
  if (!restored.ok()) {
    return absl::Status(restored.code(), absl::StrCat("cannot resume from '", stored->path,
                                                      "': ", restored.message()));
  }
  result = stored->state.result();
  *next_step = stored->state.next_step();
  wall_offset_ = result.wall_time_seconds();
  std::fprintf(stderr, "resumed from '%s' at training step %lld\n", stored->path.c_str(),
               static_cast<long long>(*next_step));
  return true;
}

absl::Status Trainer::Run(results::RunResult& result) {
  const Clock::time_point start = Clock::now();
  result.set_env(options_.env);
  result.set_seed(static_cast<int64_t>(options_.seed));
  result.set_config_text(options_.config_text.empty()
                              ? TrainerConfigText(schedule_, evaluation_, execution_)
                                                      : options_.config_text);
  CTXRL_RETURN_IF_ERROR(Setup());
  result.set_method(options_.method_label.empty() ? agent_->name() : options_.method_label);
  const int64_t total = schedule_.learning_starts() + schedule_.total_steps();
  progress_ = ProgressBar(options_.show_progress, total, options_.progress_label);
  auto wall = [&] {
    return wall_offset_ + std::chrono::duration<double>(Clock::now() - start).count();
  };

  // made once setup has succeeded, not by the caller: a run refused at setup leaves nothing
  for (const std::string* path :
       {&options_.checkpoint_path, &options_.state_path, &options_.diagnostics_path}) {
    if (path->empty()) continue;
    CTXRL_RETURN_IF_ERROR(MakeDirectories(std::filesystem::path(*path).parent_path().string()));
  }
  // held (with the run's lock) until the run returns
  std::optional<RunStateStore> store;
  int64_t first_step = 0;
  bool resumed = false;
  if (!options_.state_path.empty()) {
    CTXRL_ASSIGN_OR_RETURN(store, RunStateStore::Open(options_.state_path));
    if (options_.resume) {
      CTXRL_ASSIGN_OR_RETURN(resumed, Resume(*store, result, &first_step));
    }
  }

  if (!resumed) {
    // learning_starts vector steps of uniformly random actions
    CTXRL_RETURN_IF_ERROR(BeginTrainingEpisodes(ActMode::kRandom));
    for (int64_t step = 0; step < schedule_.learning_starts(); ++step) {
      CTXRL_RETURN_IF_ERROR(TrainingStep(ActMode::kRandom));
      progress_.Update(step + 1, "random", last_eval_);
    }
    RecordCurve(0, result);
  }

  // the diagnostics' CSV, from the update the run resumes at
  if (!options_.diagnostics_path.empty() && execution_.diagnostics_every() > 0) {
    CTXRL_ASSIGN_OR_RETURN(diagnostics_csv_,
                           DiagnosticsCsv::Open(options_.diagnostics_path, first_step));
  }
  diagnostics_time_ = Clock::now();
  diagnostics_update_ = first_step;

  // then one update per vector step, evaluating every eval_every steps and at the end (a
  // resumed run has done the evaluation of its first step)
  for (int64_t step = first_step;; ++step) {
    const bool due = step % evaluation_.every() == 0 || step == schedule_.total_steps();
    if (due && !(resumed && step == first_step)) {
      RecordCurve(step, result);
      CTXRL_RETURN_IF_ERROR(Evaluate(step, result));
      result.set_wall_time_seconds(wall());
      if (!options_.checkpoint_path.empty()) {
        CTXRL_RETURN_IF_ERROR(agent_->SaveCheckpoint(options_.checkpoint_path));
      }
      if (store.has_value()) CTXRL_RETURN_IF_ERROR(SaveRunState(*store, step, result));
      if (step == options_.pause_at_step) {
        return absl::CancelledError(absl::StrCat("paused at training step ", step,
                                                 "; resume from '", options_.state_path, "'"));
      }
    }
    if (step == schedule_.total_steps()) break;
    CTXRL_RETURN_IF_ERROR(TrainingStep(ActMode::kStochastic));
    const absl::Status updated =
        agent_->Update(buffer_->Sample(schedule_.batch_per_context(), sampler_));
    if (!updated.ok()) {
      return absl::Status(updated.code(),
                          absl::StrCat("training step ", step, ": ", updated.message()));
    }
    if (execution_.diagnostics_every() > 0 && (step + 1) % execution_.diagnostics_every() == 0) {
      CTXRL_RETURN_IF_ERROR(RecordDiagnostics(step + 1, wall(), result));
    }
    progress_.Update(schedule_.learning_starts() + step + 1, "train", progress_note_);
  }
  progress_.Finish();
  result.set_wall_time_seconds(wall());
  result.set_complete(true);
  return absl::OkStatus();
}

}  // namespace

double StoredDiscount(double env_discount, bool truncated, bool terminal_on_truncation) {
  return truncated && terminal_on_truncation ? 0.0 : env_discount;
}

absl::StatusOr<results::RunResult> Train(const TrainerOptions& options,
                                         results::RunResult* partial) {
  results::RunResult result;
  Trainer trainer(options);
  const absl::Status status = trainer.Run(result);
  if (!status.ok()) {
    if (partial != nullptr) *partial = result;
    return status;
  }
  return result;
}

}  // namespace ctxrl::rl
