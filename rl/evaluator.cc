#include "rl/evaluator.h"

#include <algorithm>
#include <utility>

#include "base/rng.h"
#include "base/status_macros.h"

namespace ctxrl::rl {

uint64_t EvaluationSeed(uint64_t run_seed) {
  return MixBits(run_seed ^ 0x6576616c5f736565ULL);  // "eval_see"
}

results::ContextSet ResultContextSet(envs::ContextSetKind kind) {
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

Evaluator::Evaluator(const EvaluatorOptions& options, Agent* agent)
    : options_(options),
      agent_(agent),
      loop_(agent, /*random_actions=*/nullptr, options.schedule.context_warm_up()),
      eval_seed_(EvaluationSeed(options.run_seed)) {}

absl::StatusOr<std::unique_ptr<Evaluator>> Evaluator::Create(const EvaluatorOptions& options,
                                                             Agent* agent) {
  std::unique_ptr<Evaluator> evaluator(new Evaluator(options, agent));
  // each set's stream is its kind's (envs::VectorEnv::CreateForContextSet)
  std::vector<envs::ContextSetKind> kinds = {envs::ContextSetKind::kTrain};
  if (options.evaluate_eval_sets) {
    kinds.push_back(envs::ContextSetKind::kEvalIn);
    kinds.push_back(envs::ContextSetKind::kEvalOut);
  }
  for (envs::ContextSetKind kind : kinds) {
    std::vector<envs::Context> contexts;
    if (kind == envs::ContextSetKind::kTrain && !options.train_contexts.empty()) {
      contexts = options.train_contexts;
    } else {
      CTXRL_ASSIGN_OR_RETURN(contexts, envs::MakeContextSet(options.env, kind, 20));
    }
    CTXRL_ASSIGN_OR_RETURN(EvalEnv eval, evaluator->MakeEvalEnv(ResultContextSet(kind), contexts,
                                                                static_cast<uint64_t>(kind)));
    evaluator->sets_.push_back(std::move(eval));
  }
  evaluator->episodes_started_.assign(evaluator->sets_.size(), 0);
  return evaluator;
}

absl::StatusOr<Evaluator::EvalEnv> Evaluator::MakeEvalEnv(
    results::ContextSet set, const std::vector<envs::Context>& contexts, uint64_t stream) const {
  const int side_by_side = EvalSideBySide();
  std::vector<envs::Context> copies;
  for (int c = 0; c < side_by_side; ++c) {
    copies.insert(copies.end(), contexts.begin(), contexts.end());
  }
  CTXRL_ASSIGN_OR_RETURN(std::unique_ptr<envs::VectorEnv> env,
                         envs::VectorEnv::Create(options_.env, std::move(copies), eval_seed_,
                                                 stream, options_.env_options));
  EvalEnv eval;
  eval.set = set;
  eval.acting = MakeActingEnv(std::move(env), agent_->window(), options_.context_ranges);
  eval.num_contexts = static_cast<int>(contexts.size());
  eval.stream = stream;
  return eval;
}

int Evaluator::EvalSideBySide() const {
  if (options_.evaluation.side_by_side() > 0) return options_.evaluation.side_by_side();
  return envs::IsMujocoEnv(options_.env) ? 1 : options_.evaluation.episodes();
}

int Evaluator::ResetsPerEpisode() const {
  return agent_->window() > 0 && options_.schedule.context_warm_up() ? 2 : 1;
}

void Evaluator::RecordRepresentation(const ActingEnv& acting, int rows,
                                     results::RepresentationSamples& samples) {
  const tensor::Tensor z = agent_->Representation(ActingInputs(acting));
  if (!z.defined()) return;
  samples.set_z_dim(static_cast<int32_t>(z.dim(1)));
  samples.mutable_z()->Add(z.data(), z.data() + rows * z.dim(1));
  for (int i = 0; i < rows; ++i) {
    samples.add_context_index(i);
    for (double v : envs::ContextVector(options_.context_ranges, acting.env->contexts()[i])) {
      samples.add_context_values(v);
    }
  }
}

absl::Status Evaluator::Evaluate(int64_t step, results::RunResult& result) {
  results::Evaluation* evaluation = result.add_evaluations();
  evaluation->set_step(step);
  const int episodes = options_.evaluation.episodes();
  const int resets = ResetsPerEpisode();
  for (size_t s = 0; s < sets_.size(); ++s) {
    EvalEnv& eval = sets_[s];
    ActingEnv& acting = eval.acting;
    const int n = eval.num_contexts;
    const int64_t episodes_started = episodes_started_[s];
    results::SetEvaluation* set_result = evaluation->add_sets();
    set_result->set_set(eval.set);
    for (int i = 0; i < n; ++i) {
      results::ContextReturns* context = set_result->add_contexts();
      context->set_context_index(i);
      for (const auto& [name, value] : acting.env->contexts()[i].values) {
        results::ContextValue* v = context->add_values();
        v->set_name(name);
        v->set_value(value);
      }
    }
    results::RepresentationSamples representation;
    representation.set_step(step);
    representation.set_set(eval.set);
    for (const envs::ContextRange& range : options_.context_ranges) {
      representation.add_context_names(range.name);
    }
    // round r's episodes, e = r·copies + c, each reset k with the seed it would have, had
    // context i's episodes run one after another
    const int stride = options_.evaluation.representation_stride();
    const int instances = acting.env->num_envs();
    std::vector<uint64_t> seeds(static_cast<size_t>(instances));
    std::vector<double> returns(static_cast<size_t>(instances));
    for (int first = 0; first < episodes; first += instances / n) {
      const EpisodeReset reset = [&](int k) {
        for (int j = 0; j < instances; ++j) {
          const int64_t e = first + j / n;
          seeds[static_cast<size_t>(j)] =
              envs::EpisodeSeed(eval_seed_, eval.stream, j % n, episodes_started + resets * e + k);
        }
        return acting.env->ResetWithSeeds(seeds);
      };
      CTXRL_RETURN_IF_ERROR(loop_.BeginEpisodes(acting, ActMode::kDeterministic, reset));
      std::fill(returns.begin(), returns.end(), 0.0);
      for (int64_t t = 0; !acting.env->timestep().last(); ++t) {
        // z of each context's first episode
        if (first == 0 && stride > 0 && t % stride == 0) {
          RecordRepresentation(acting, n, representation);
        }
        CTXRL_RETURN_IF_ERROR(loop_.Step(acting, ActMode::kDeterministic,
                                         [&](int j, const TransitionView& transition, bool) {
                                           returns[static_cast<size_t>(j)] += transition.reward;
                                         }));
      }
      for (int j = 0; j < instances && first + j / n < episodes; ++j) {
        set_result->mutable_contexts(j % n)->add_episode_returns(returns[static_cast<size_t>(j)]);
      }
    }
    episodes_started_[s] += int64_t{resets} * episodes;
    if (representation.z_size() > 0) *result.add_representations() = std::move(representation);
  }
  return absl::OkStatus();
}

}  // namespace ctxrl::rl
