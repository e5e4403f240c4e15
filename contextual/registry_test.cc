#include "contextual/registry.h"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "absl/strings/str_join.h"
#include "base/file_io.h"
#include "base/status_matchers.h"
#include "envs/context_sets.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "rl/agent.h"
#include "rl/amago/amago_config.h"
#include "rl/amago/amago_config.pb.h"
#include "rl/sac_config.h"

namespace ctxrl::contextual {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

rl::MethodEnvironment DiEnvironment() {
  rl::MethodEnvironment environment;
  environment.env = "di";
  environment.observation_dim = 4;
  environment.action_dim = 2;
  environment.context = *envs::ContextRanges("di");
  environment.sac.add_hidden_sizes(256);
  environment.sac.add_hidden_sizes(256);
  environment.seed = 1;
  return environment;
}

// The paper's methods lead, in its Table 2 order: the context methods of SAC, then the agents of
// their own. A method the paper does not have comes after the paper's of its kind, so adding one
// needs no edit here.
TEST(RegistryTest, ThePapersMethodsLeadInItsOrderThenTheAgentsOfTheirOwn) {
  std::vector<std::string> methods = KnownMethods();
  const std::vector<std::string> agents = KnownAgents();
  ASSERT_GE(agents.size(), methods.size() + 2);
  EXPECT_TRUE(std::equal(methods.begin(), methods.end(), agents.begin()));
  EXPECT_EQ(agents[methods.size()], "amago");
  EXPECT_EQ(agents[methods.size() + 1], "amago_reduced");
  methods.resize(std::min<size_t>(methods.size(), 7));
  EXPECT_THAT(methods,
              ElementsAre("dr", "concat", "da", "dma", "dma_pearl", "dma_star", "dma_star_sh"));
  EXPECT_EQ(KnownAgentsList(), absl::StrJoin(agents, ", "));
}

TEST(RegistryTest, EveryMethodHasAPresetNamingItThatBuildsForDi) {
  for (const std::string& name : KnownMethods()) {
    ASSERT_OK_AND_ASSIGN(RunConfig preset, MethodPreset(name));
    EXPECT_EQ(preset.name(), name);
    ASSERT_OK_AND_ASSIGN(rl::MethodFactory make, MakeMethodFactory(name, preset.method()));
    ASSERT_OK_AND_ASSIGN(std::unique_ptr<rl::ContextMethod> method, make(DiEnvironment()));
    ASSERT_OK_AND_ASSIGN(std::string paper_name, PaperName(name));
    EXPECT_EQ(method->name(), paper_name);
  }
}

rl::AgentEnvironment DiAgentEnvironment() {
  rl::AgentEnvironment environment;
  static_cast<rl::RunEnvironment&>(environment) = DiEnvironment();
  environment.action_minimum.assign(2, -1.0);
  environment.action_maximum.assign(2, 1.0);
  return environment;
}

TEST(RegistryTest, EveryNameBuildsItsAgentForDiUnderItsPaperName) {
  for (const std::string& name : KnownAgents()) {
    ASSERT_OK_AND_ASSIGN(RunConfig preset, MethodPreset(name));
    EXPECT_EQ(preset.name(), name);
    ASSERT_OK_AND_ASSIGN(rl::AgentFactory make, MakeAgentFactory(preset));
    ASSERT_OK_AND_ASSIGN(std::unique_ptr<rl::Agent> agent, make(DiAgentEnvironment()));
    ASSERT_OK_AND_ASSIGN(std::string paper_name, PaperName(name));
    EXPECT_EQ(agent->name(), paper_name);
  }
  ASSERT_OK_AND_ASSIGN(std::string amago, PaperName("amago"));
  EXPECT_EQ(amago, "Amago");
}

TEST(RegistryTest, AmagoIsAnAgentNotAContextMethodAndItsConfigIsValidated) {
  ASSERT_OK_AND_ASSIGN(RunConfig preset, MethodPreset("amago"));
  EXPECT_EQ(preset.schedule().batch_per_context(), 1);
  EXPECT_THAT(MakeMethodFactory("amago", preset.method()).status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("MakeAgentFactory")));
  // a SAC method's config is refused, as is Amago's for a SAC method
  RunConfig wrong_kind = preset;
  wrong_kind.mutable_method();
  EXPECT_THAT(MakeAgentFactory(wrong_kind).status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("'amago' is an agent of its own, not SAC with a context method")));
  ASSERT_OK_AND_ASSIGN(RunConfig dr, MethodPreset("dr"));
  dr.mutable_amago();
  EXPECT_THAT(MakeAgentFactory(dr).status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("its config is `method { ... }`, not `amago { ... }`")));
  preset.mutable_amago()->set_num_critics(2);
  preset.mutable_amago()->set_num_critics_td(3);
  EXPECT_THAT(
      MakeAgentFactory(preset).status(),
      StatusIs(absl::StatusCode::kInvalidArgument,
               HasSubstr("AmagoConfig.num_critics_td = 3; expected in [1, num_critics = 2]")));
}

TEST(RegistryTest, TheReducedAmagoIsTheAmagoPresetAtTheSizesOfItsAmagoConfigOverrides) {
  ASSERT_OK_AND_ASSIGN(RunConfig paper_sized, MethodPreset("amago"));
  ASSERT_OK_AND_ASSIGN(RunConfig reduced, MethodPreset("amago_reduced"));
  EXPECT_EQ(reduced.schedule().SerializeAsString(), paper_sized.schedule().SerializeAsString());
  ASSERT_OK_AND_ASSIGN(std::string text, ReadFile("rl/amago/presets/amago2_reduced.pbtxt"));
  ASSERT_OK_AND_ASSIGN(rl::amago::AmagoConfig overrides, rl::amago::ParseAmagoConfig(text));
  EXPECT_EQ(reduced.amago().SerializeAsString(), overrides.SerializeAsString());
  EXPECT_EQ(reduced.amago().num_critics(), 2);
  EXPECT_EQ(reduced.amago().critic_kind(), rl::amago::CRITIC_KIND_TWO_HOT);
  ASSERT_OK_AND_ASSIGN(std::string paper_name, PaperName("amago_reduced"));
  EXPECT_EQ(paper_name, "Amago (reduced)");
}

TEST(RegistryTest, UnknownNamesListTheKnownOnes) {
  const absl::Status unknown = MethodPreset("dma_strar").status();
  EXPECT_EQ(unknown.code(), absl::StatusCode::kNotFound);
  EXPECT_EQ(unknown.message(), "unknown method 'dma_strar'; known: " + KnownAgentsList());
  EXPECT_THAT(std::string(unknown.message()),
              HasSubstr("; known: dr, concat, da, dma, dma_pearl, dma_star, dma_star_sh, "));
  EXPECT_THAT(std::string(unknown.message()), HasSubstr(", amago, amago_reduced"));
  EXPECT_THAT(MakeMethodFactory("conact", MethodConfig()).status(),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("known: dr, concat, da")));
}

// contextual/presets/ holds no stray file: each preset is a registered method's (a preset whose
// method is gone, or misspelt, would otherwise sit unused in the binary)
TEST(RegistryTest, EveryPresetFileIsARegisteredMethods) {
  int presets = 0;
  for (const auto& entry : std::filesystem::directory_iterator("contextual/presets")) {
    if (entry.path().extension() != ".pbtxt") continue;
    ++presets;
    EXPECT_OK(PaperName(entry.path().stem().string()).status()) << entry.path();
  }
  EXPECT_GT(presets, 0);
}

TEST(RegistryTest, AwareMethodsRefuseAnEnvWithoutAnExplicitContext) {
  rl::MethodEnvironment environment = DiEnvironment();
  environment.env = "fake";
  environment.context.clear();
  for (const char* name : {"concat", "da"}) {
    ASSERT_OK_AND_ASSIGN(RunConfig preset, MethodPreset(name));
    ASSERT_OK_AND_ASSIGN(rl::MethodFactory make, MakeMethodFactory(name, preset.method()));
    EXPECT_THAT(make(environment).status(),
                StatusIs(absl::StatusCode::kFailedPrecondition,
                         HasSubstr("needs an explicit context; env 'fake' has none")));
  }
}

TEST(RegistryTest, AnAdapterWiderThanTheTrunkIsRefusedBeforeTraining) {
  ASSERT_OK_AND_ASSIGN(RunConfig preset, MethodPreset("da"));
  preset.mutable_method()->mutable_adapter()->set_bottleneck(512);
  ASSERT_OK_AND_ASSIGN(rl::MethodFactory make, MakeMethodFactory("da", preset.method()));
  EXPECT_THAT(make(DiEnvironment()).status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("MethodConfig.adapter.bottleneck = 512; expected <= the trunk "
                                 "width 256")));
}

}  // namespace
}  // namespace ctxrl::contextual
