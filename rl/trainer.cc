#include "rl/trainer.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <deque>
#include <memory>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "base/check.h"
#include "base/rng.h"
#include "base/status_macros.h"
#include "envs/context_sets.h"
#include "envs/registry.h"
#include "envs/vector_env.h"
#include "rl/replay_buffer.h"
#include "rl/sac.h"
#include "rl/sac_config.h"
#include "tensor/gemm.h"
#include "tensor/tensor.h"

namespace ctxrl::rl {
namespace {

using Clock = std::chrono::steady_clock;

results::ContextSet ToProtoSet(envs::ContextSetKind kind) {
  switch (kind) {
    case envs::ContextSetKind::kTrain:
      return results::CONTEXT_SET_TRAIN;
    case envs::ContextSetKind::kEvalIn:
      return results::CONTEXT_SET_EVAL_IN;
    case envs::ContextSetKind::kEvalOut:
      return results::CONTEXT_SET_EVAL_OUT;
  }
  return results::CONTEXT_SET_UNSPECIFIED;
}

const char* SetName(results::ContextSet set) {
  switch (set) {
    case results::CONTEXT_SET_TRAIN:
      return "train";
    case results::CONTEXT_SET_EVAL_IN:
      return "eval_in";
    case results::CONTEXT_SET_EVAL_OUT:
      return "eval_out";
    default:
      return "?";
  }
}

std::string Duration(double seconds) {
  const int64_t s = static_cast<int64_t>(seconds + 0.5);
  if (s >= 3600) return absl::StrFormat("%dh%02dm", s / 3600, (s % 3600) / 60);
  if (s >= 60) return absl::StrFormat("%dm%02ds", s / 60, s % 60);
  return absl::StrFormat("%ds", s);
}

tensor::Tensor ObservationTensor(const envs::VectorTimeStep& ts) {
  tensor::Tensor obs = tensor::Tensor::Empty({ts.num_envs, ts.observation_dim});
  for (int64_t i = 0; i < obs.size(); ++i) obs[i] = static_cast<float>(ts.observations[i]);
  return obs;
}

// One line per second (in place on a terminal, every 10 s otherwise) on stderr.
class Progress {
 public:
  Progress(bool enabled, int64_t total) : enabled_(enabled), total_(total), tty_(isatty(2)) {}
  void Update(int64_t done, const char* phase, const std::string& last_eval) {
    if (!enabled_) return;
    const Clock::time_point now = Clock::now();
    const double since = std::chrono::duration<double>(now - last_print_).count();
    if (done < total_ && since < (tty_ ? 1.0 : 10.0)) return;
    last_print_ = now;
    // the rate since the previous line (random steps are much faster than training steps)
    const double window = std::chrono::duration<double>(now - window_start_).count();
    const double rate = window > 0 ? (done - window_done_) / window : 0.0;
    window_start_ = now;
    window_done_ = done;
    const double eta = rate > 0 ? (total_ - done) / rate : 0.0;
    std::fprintf(stderr, "%s[%s] step %lld/%lld  %.0f steps/s  ETA %s  last eval: %s%s",
                 tty_ ? "\r\033[K" : "", phase, static_cast<long long>(done),
                 static_cast<long long>(total_), rate, Duration(eta).c_str(),
                 last_eval.empty() ? "-" : last_eval.c_str(), tty_ ? "" : "\n");
    std::fflush(stderr);
  }
  void Log(const std::string& line) {
    if (!enabled_) return;
    std::fprintf(stderr, "%s%s\n", tty_ ? "\r\033[K" : "", line.c_str());
  }
  void Finish() {
    if (enabled_ && tty_) std::fprintf(stderr, "\n");
  }

 private:
  bool enabled_;
  int64_t total_;
  bool tty_;
  Clock::time_point window_start_ = Clock::now();
  int64_t window_done_ = 0;
  Clock::time_point last_print_ = Clock::time_point();
};

// The last K transitions of every instance of a VectorEnv, oldest first: what the policy's
// context module sees when acting (the window *before* the transition about to be taken).
class ActingWindows {
 public:
  ActingWindows(int num_envs, int window, int obs_dim, int act_dim)
      : k_(window), o_(obs_dim), a_(act_dim), tokens_(num_envs) {}

  struct Token {
    std::vector<double> observation, action, next_observation;
    double reward = 0.0;
  };

  int window() const { return k_; }
  // K padding tokens from the first observation (as the replay buffer's padding).
  void Pad(int i, absl::Span<const double> first) {
    tokens_[i].clear();
    for (int k = 0; k < k_; ++k) {
      tokens_[i].push_back({{first.begin(), first.end()},
                            std::vector<double>(a_, 0.0),
                            {first.begin(), first.end()},
                            0.0});
    }
  }
  void Push(int i, absl::Span<const double> obs, absl::Span<const double> act, double reward,
            absl::Span<const double> next) {
    if (k_ == 0) return;
    tokens_[i].push_back(
        {{obs.begin(), obs.end()}, {act.begin(), act.end()}, {next.begin(), next.end()}, reward});
    while (static_cast<int>(tokens_[i].size()) > k_) tokens_[i].pop_front();
  }
  // The tokens of instance i as replay prefix views (valid while this object is unchanged).
  std::vector<TransitionView> Views(int i) const {
    std::vector<TransitionView> views;
    for (const Token& t : tokens_[i]) {
      views.push_back({t.observation, t.action, t.reward, t.next_observation, 1.0});
    }
    return views;
  }
  // Writes the window tensors [num_envs, K, ...] of `batch`.
  void Fill(TransitionBatch& batch) const {
    if (k_ == 0) return;
    const int64_t n = static_cast<int64_t>(tokens_.size());
    batch.window_observations = tensor::Tensor::Empty({n, k_, o_});
    batch.window_actions = tensor::Tensor::Empty({n, k_, a_});
    batch.window_rewards = tensor::Tensor::Empty({n, k_, 1});
    batch.window_next_observations = tensor::Tensor::Empty({n, k_, o_});
    for (int64_t i = 0; i < n; ++i) {
      CTXRL_CHECK_EQ(static_cast<int>(tokens_[i].size()), k_) << "window of instance " << i;
      for (int k = 0; k < k_; ++k) {
        const Token& t = tokens_[i][k];
        const int64_t w = i * k_ + k;
        for (int j = 0; j < o_; ++j) {
          batch.window_observations[w * o_ + j] = static_cast<float>(t.observation[j]);
          batch.window_next_observations[w * o_ + j] = static_cast<float>(t.next_observation[j]);
        }
        for (int j = 0; j < a_; ++j)
          batch.window_actions[w * a_ + j] = static_cast<float>(t.action[j]);
        batch.window_rewards[w] = static_cast<float>(t.reward);
      }
    }
  }

 private:
  int k_, o_, a_;
  std::vector<std::deque<Token>> tokens_;
};

// How actions are chosen.
enum class ActMode { kRandom, kStochastic, kDeterministic };

class Trainer {
 public:
  explicit Trainer(const TrainerOptions& options)
      : options_(options), config_(options.config), progress_(options.show_progress, 0) {}

  absl::Status Run(results::RunResult& result);

 private:
  absl::Status Setup();
  // Actions [num_envs * action_dim] for the current observations of `env`.
  std::vector<double> Actions(const envs::VectorEnv& env, const ActingWindows& windows,
                              ActMode mode);
  // Resets `env` and, with a window, pads it or fills it by a K-step warm-up rollout followed
  // by another reset (DESIGN.md §5).
  absl::Status BeginEpisodes(envs::VectorEnv& env, ActingWindows& windows, ActMode mode);
  // BeginEpisodes for the training env, and the replay buffer's episode starts.
  absl::Status BeginTrainingEpisodes(ActMode mode);
  // One vector step of the training env; stores the transitions and restarts the episodes
  // when they end.
  absl::Status TrainingStep(ActMode mode);
  absl::Status Evaluate(int64_t step, results::RunResult& result);
  void RecordCurve(int64_t step, results::RunResult& result);

  TrainerOptions options_;
  SacConfig config_;
  Progress progress_;
  NoContextModule no_context_;
  ContextModule* method_ = nullptr;
  std::unique_ptr<envs::VectorEnv> train_env_;
  std::unique_ptr<ActingWindows> train_windows_;
  Rng random_actions_{0};
  std::vector<std::pair<results::ContextSet, std::unique_ptr<envs::VectorEnv>>> eval_envs_;
  std::unique_ptr<MultiContextReplayBuffer> buffer_;
  std::unique_ptr<SacLearner> learner_;
  int obs_dim_ = 0, act_dim_ = 0;
  std::vector<double> episode_returns_;  // [num_envs], running
  double curve_sum_ = 0.0;
  int64_t curve_count_ = 0;
  std::string last_eval_;
};

absl::Status Trainer::Setup() {
  CTXRL_RETURN_IF_ERROR(ValidateSacConfig(config_));
  method_ = options_.method != nullptr ? options_.method : &no_context_;
  envs::VectorEnvOptions env_options;
  env_options.num_threads = config_.env_threads();
  tensor::SetGemmThreads(config_.gemm_threads());
  // training contexts: given, or num_train_envs evenly spaced instances of the training set
  std::vector<envs::Context> contexts = options_.train_contexts;
  if (contexts.empty()) {
    CTXRL_ASSIGN_OR_RETURN(std::vector<envs::Context> all,
                           envs::MakeContextSet(options_.env, envs::ContextSetKind::kTrain));
    for (int index :
         envs::numpy::EquidistantIndices(static_cast<int>(all.size()), config_.num_train_envs())) {
      contexts.push_back(all[index]);
    }
  }
  CTXRL_ASSIGN_OR_RETURN(train_env_, envs::VectorEnv::Create(options_.env, contexts, options_.seed,
                                                             /*set_stream=*/0, env_options));
  // evaluation envs: a derived seed, so that no evaluation episode replays a training one
  const uint64_t eval_seed = MixBits(options_.seed ^ 0x6576616c5f736565ULL);
  std::unique_ptr<envs::VectorEnv> train_eval;
  if (options_.train_contexts.empty()) {
    CTXRL_ASSIGN_OR_RETURN(
        train_eval, envs::VectorEnv::CreateForContextSet(options_.env, envs::ContextSetKind::kTrain,
                                                         eval_seed, env_options));
  } else {
    CTXRL_ASSIGN_OR_RETURN(
        train_eval, envs::VectorEnv::Create(options_.env, contexts, eval_seed, 0, env_options));
  }
  eval_envs_.emplace_back(results::CONTEXT_SET_TRAIN, std::move(train_eval));
  if (options_.evaluate_eval_sets) {
    for (envs::ContextSetKind kind :
         {envs::ContextSetKind::kEvalIn, envs::ContextSetKind::kEvalOut}) {
      CTXRL_ASSIGN_OR_RETURN(
          std::unique_ptr<envs::VectorEnv> env,
          envs::VectorEnv::CreateForContextSet(options_.env, kind, eval_seed, env_options));
      eval_envs_.emplace_back(ToProtoSet(kind), std::move(env));
    }
  }

  const envs::EnvSpec& spec = train_env_->spec();
  obs_dim_ = spec.observation.dim;
  act_dim_ = spec.action.dim;
  const int n = train_env_->num_envs();
  ReplayBufferOptions buffer_options;
  buffer_options.num_contexts = n;
  buffer_options.capacity_per_context = config_.buffer_capacity() / n;
  buffer_options.observation_dim = obs_dim_;
  buffer_options.action_dim = act_dim_;
  buffer_options.window = method_->window();
  const int64_t episode_slots = spec.max_episode_steps + method_->window();
  if (buffer_options.capacity_per_context < 2 * episode_slots) {
    return absl::InvalidArgumentError(absl::StrCat(
        "SacConfig.buffer_capacity = ", config_.buffer_capacity(), " gives ",
        buffer_options.capacity_per_context, " slots per context; expected >= ", 2 * episode_slots,
        " (two episodes of ", options_.env, ")"));
  }
  buffer_ = std::make_unique<MultiContextReplayBuffer>(buffer_options);

  SacDimensions dims;
  dims.observation_dim = obs_dim_;
  dims.action_dim = act_dim_;
  dims.action_minimum = spec.action.minimum;
  dims.action_maximum = spec.action.maximum;
  learner_ = std::make_unique<SacLearner>(config_, dims, method_, options_.seed);
  train_windows_ = std::make_unique<ActingWindows>(n, method_->window(), obs_dim_, act_dim_);
  random_actions_ = Rng(options_.seed, 3);
  episode_returns_.assign(n, 0.0);
  return absl::OkStatus();
}

std::vector<double> Trainer::Actions(const envs::VectorEnv& env, const ActingWindows& windows,
                                     ActMode mode) {
  const int n = env.num_envs();
  std::vector<double> actions(static_cast<size_t>(n) * act_dim_);
  if (mode == ActMode::kRandom) {
    // (notes §3) uniformly random actions before learning starts
    const envs::BoundedSpec& bounds = env.spec().action;
    for (size_t k = 0; k < actions.size(); ++k) {
      const int j = static_cast<int>(k % act_dim_);
      actions[k] = random_actions_.Uniform(bounds.minimum[j], bounds.maximum[j]);
    }
    return actions;
  }
  TransitionBatch inputs;
  inputs.observations = ObservationTensor(env.timestep());
  inputs.context_indices.resize(n);
  for (int i = 0; i < n; ++i) inputs.context_indices[i] = i;
  windows.Fill(inputs);
  const tensor::Tensor a = learner_->Act(inputs, mode == ActMode::kDeterministic);
  for (int64_t k = 0; k < a.size(); ++k) actions[k] = a[k];
  return actions;
}

absl::Status Trainer::BeginEpisodes(envs::VectorEnv& env, ActingWindows& windows, ActMode mode) {
  CTXRL_RETURN_IF_ERROR(env.Reset());
  const int n = env.num_envs();
  if (windows.window() == 0) return absl::OkStatus();
  for (int i = 0; i < n; ++i) windows.Pad(i, env.timestep().observation(i));
  if (!config_.context_warm_up()) return absl::OkStatus();
  // warm-up: K steps in the same contexts fill the window, then the real episode starts
  for (int k = 0; k < windows.window() && !env.timestep().last(); ++k) {
    const std::vector<double> observations = env.timestep().observations;
    const std::vector<double> actions = Actions(env, windows, mode);
    CTXRL_RETURN_IF_ERROR(env.Step(actions));
    for (int i = 0; i < n; ++i) {
      windows.Push(i, absl::MakeConstSpan(&observations[i * obs_dim_], obs_dim_),
                   absl::MakeConstSpan(&actions[i * act_dim_], act_dim_), env.timestep().rewards[i],
                   env.timestep().observation(i));
    }
  }
  return env.Reset();
}

absl::Status Trainer::BeginTrainingEpisodes(ActMode mode) {
  CTXRL_RETURN_IF_ERROR(BeginEpisodes(*train_env_, *train_windows_, mode));
  for (int i = 0; i < train_env_->num_envs(); ++i) {
    if (train_windows_->window() > 0 && config_.context_warm_up()) {
      buffer_->StartEpisode(i, train_windows_->Views(i));
    } else {
      buffer_->StartEpisode(i, train_env_->timestep().observation(i));
    }
  }
  return absl::OkStatus();
}

absl::Status Trainer::TrainingStep(ActMode mode) {
  const int n = train_env_->num_envs();
  const std::vector<double> actions = Actions(*train_env_, *train_windows_, mode);
  // the observations before the step: copy, the env overwrites its timestep
  const std::vector<double> observations = train_env_->timestep().observations;
  CTXRL_RETURN_IF_ERROR(train_env_->Step(actions));
  const envs::VectorTimeStep& ts = train_env_->timestep();
  for (int i = 0; i < n; ++i) {
    TransitionView transition;
    transition.observation = absl::MakeConstSpan(&observations[i * obs_dim_], obs_dim_);
    transition.action = absl::MakeConstSpan(&actions[i * act_dim_], act_dim_);
    transition.reward = ts.rewards[i];
    transition.next_observation = ts.observation(i);
    transition.discount =
        StoredDiscount(ts.discounts[i], ts.truncated[i] != 0, config_.terminal_on_truncation());
    buffer_->Add(i, transition);
    train_windows_->Push(i, transition.observation, transition.action, transition.reward,
                         transition.next_observation);
    episode_returns_[i] += ts.rewards[i];
  }
  if (ts.last()) {
    for (int i = 0; i < n; ++i) {
      curve_sum_ += episode_returns_[i];
      ++curve_count_;
      episode_returns_[i] = 0.0;
    }
    CTXRL_RETURN_IF_ERROR(BeginTrainingEpisodes(mode));
  }
  return absl::OkStatus();
}

void Trainer::RecordCurve(int64_t step, results::RunResult& result) {
  if (curve_count_ == 0) return;
  results::LearningCurvePoint* point = result.add_learning_curve();
  point->set_step(step);
  point->set_mean_episode_return(curve_sum_ / curve_count_);
  curve_sum_ = 0.0;
  curve_count_ = 0;
}

absl::Status Trainer::Evaluate(int64_t step, results::RunResult& result) {
  results::Evaluation* evaluation = result.add_evaluations();
  evaluation->set_step(step);
  std::string summary = absl::StrCat("@", step);
  for (auto& [set, env] : eval_envs_) {
    const int n = env->num_envs();
    results::SetEvaluation* set_result = evaluation->add_sets();
    set_result->set_set(set);
    for (int i = 0; i < n; ++i) {
      results::ContextReturns* context = set_result->add_contexts();
      context->set_context_index(i);
      for (const auto& [name, value] : env->contexts()[i].values) {
        results::ContextValue* v = context->add_values();
        v->set_name(name);
        v->set_value(value);
      }
    }
    ActingWindows windows(n, method_->window(), obs_dim_, act_dim_);
    for (int e = 0; e < config_.eval_episodes(); ++e) {
      CTXRL_RETURN_IF_ERROR(BeginEpisodes(*env, windows, ActMode::kDeterministic));
      std::vector<double> returns(n, 0.0);
      while (!env->timestep().last()) {
        const std::vector<double> observations = env->timestep().observations;
        const std::vector<double> actions = Actions(*env, windows, ActMode::kDeterministic);
        CTXRL_RETURN_IF_ERROR(env->Step(actions));
        for (int i = 0; i < n; ++i) {
          returns[i] += env->timestep().rewards[i];
          windows.Push(i, absl::MakeConstSpan(&observations[i * obs_dim_], obs_dim_),
                       absl::MakeConstSpan(&actions[i * act_dim_], act_dim_),
                       env->timestep().rewards[i], env->timestep().observation(i));
        }
      }
      for (int i = 0; i < n; ++i) set_result->mutable_contexts(i)->add_episode_returns(returns[i]);
    }
    absl::StrAppendFormat(&summary, " %s %.1f", SetName(set), SetAverageReturn(*set_result));
  }
  last_eval_ = summary;
  progress_.Log(absl::StrCat("evaluation ", summary));
  return absl::OkStatus();
}

absl::Status Trainer::Run(results::RunResult& result) {
  const Clock::time_point start = Clock::now();
  result.set_env(options_.env);
  result.set_method(options_.method_name);
  result.set_seed(static_cast<int64_t>(options_.seed));
  result.set_config_text(SacConfigToText(config_));
  CTXRL_RETURN_IF_ERROR(Setup());
  const int64_t total = config_.learning_starts() + config_.total_steps();
  progress_ = Progress(options_.show_progress, total);
  auto wall = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };

  // (notes §3) learning_starts vector steps of uniformly random actions
  CTXRL_RETURN_IF_ERROR(BeginTrainingEpisodes(ActMode::kRandom));
  for (int64_t step = 0; step < config_.learning_starts(); ++step) {
    CTXRL_RETURN_IF_ERROR(TrainingStep(ActMode::kRandom));
    progress_.Update(step + 1, "random", last_eval_);
  }
  RecordCurve(0, result);

  // then one update per vector step, evaluating every eval_every steps and at the end
  Rng sampler(options_.seed, 4);
  for (int64_t step = 0;; ++step) {
    if (step % config_.eval_every() == 0 || step == config_.total_steps()) {
      RecordCurve(step, result);
      CTXRL_RETURN_IF_ERROR(Evaluate(step, result));
      result.set_wall_time_seconds(wall());
      if (!options_.checkpoint_path.empty()) {
        CTXRL_RETURN_IF_ERROR(learner_->SaveCheckpoint(options_.checkpoint_path));
      }
    }
    if (step == config_.total_steps()) break;
    CTXRL_RETURN_IF_ERROR(TrainingStep(ActMode::kStochastic));
    const absl::StatusOr<SacMetrics> metrics =
        learner_->Update(buffer_->Sample(config_.batch_per_context(), sampler));
    if (!metrics.ok()) {
      return absl::Status(metrics.status().code(),
                          absl::StrCat("training step ", step, ": ", metrics.status().message()));
    }
    progress_.Update(config_.learning_starts() + step + 1, "train", last_eval_);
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

double SetAverageReturn(const results::SetEvaluation& set) {
  if (set.contexts_size() == 0) return 0.0;
  double total = 0.0;
  for (const results::ContextReturns& context : set.contexts()) {
    double sum = 0.0;
    for (double r : context.episode_returns()) sum += r;
    total += context.episode_returns_size() > 0 ? sum / context.episode_returns_size() : 0.0;
  }
  return total / set.contexts_size();
}

std::string ResultTable(const results::RunResult& result) {
  std::string out = absl::StrFormat("%s / %s / seed %d\n%10s", result.env(), result.method(),
                                    result.seed(), "step");
  if (result.evaluations_size() == 0) return out + "\n(no evaluations)\n";
  for (const results::SetEvaluation& set : result.evaluations(0).sets()) {
    absl::StrAppendFormat(&out, " %10s", SetName(set.set()));
  }
  out += "\n";
  for (const results::Evaluation& evaluation : result.evaluations()) {
    absl::StrAppendFormat(&out, "%10d", evaluation.step());
    for (const results::SetEvaluation& set : evaluation.sets()) {
      absl::StrAppendFormat(&out, " %10.2f", SetAverageReturn(set));
    }
    out += "\n";
  }
  // run score per set: max of the last two evaluations (notes §4)
  absl::StrAppendFormat(&out, "%10s", "score");
  const int last = result.evaluations_size() - 1;
  for (int s = 0; s < result.evaluations(last).sets_size(); ++s) {
    double score = SetAverageReturn(result.evaluations(last).sets(s));
    if (last > 0 && result.evaluations(last - 1).sets_size() > s) {
      score = std::max(score, SetAverageReturn(result.evaluations(last - 1).sets(s)));
    }
    absl::StrAppendFormat(&out, " %10.2f", score);
  }
  return out + "\n";
}

absl::StatusOr<results::RunResult> Train(const TrainerOptions& options, results::RunResult* partial) {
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
