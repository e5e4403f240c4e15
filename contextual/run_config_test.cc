#include "contextual/run_config.h"

#include <algorithm>
#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "base/file_io.h"
#include "base/status_matchers.h"
#include "base/text_proto.h"
#include "contextual/legacy_run_config.h"
#include "gmock/gmock.h"
#include "google/protobuf/descriptor.h"
#include "gtest/gtest.h"

namespace ctxrl::contextual {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;

constexpr const char* kPresets[] = {"dr",       "concat",      "da",    "dma",          "dma_pearl",
                                    "dma_star", "dma_star_sh", "amago", "amago_reduced"};

TEST(RunConfigTest, EveryPresetIsInTheCurrentFormatAndValidates) {
  for (const char* name : kPresets) {
    SCOPED_TRACE(name);
    ASSERT_OK_AND_ASSIGN(const std::string text,
                         ReadFile(absl::StrCat("contextual/presets/", name, ".pbtxt")));
    RunConfig config;
    ASSERT_OK(ParseTextProto(text, "RunConfig", &config));  // no conversion needed
    EXPECT_OK(ValidateRunConfig(config));
    EXPECT_EQ(config.name(), name);
  }
}

// The fuzz corpus keeps the presets as they were written before the split
// (contextual/fuzz/run_config/preset_<name>.textproto): each reads as today's.
TEST(RunConfigTest, ThePresetsInTheOldFormatReadAsTheCurrentOnes) {
  for (const char* name : kPresets) {
    SCOPED_TRACE(name);
    ASSERT_OK_AND_ASSIGN(const std::string old_text,
                         ReadFile(absl::StrCat("contextual/fuzz/run_config/preset_", name,
                                               ".textproto")));
    ASSERT_OK_AND_ASSIGN(const std::string text,
                         ReadFile(absl::StrCat("contextual/presets/", name, ".pbtxt")));
    ASSERT_OK_AND_ASSIGN(const RunConfig converted, ParseRunConfig(old_text));
    ASSERT_OK_AND_ASSIGN(const RunConfig current, ParseRunConfig(text));
    EXPECT_EQ(RunConfigKey(TextProtoString(converted)), RunConfigKey(TextProtoString(current)));
  }
}

// Every field of the old SacConfig and MethodConfig has one place in MovedFields, and the
// conversion carries each value there.
TEST(RunConfigTest, EveryOldFieldMovesToItsNewPlaceWithItsValue) {
  std::vector<std::string> old_paths;
  for (const MovedField& moved : MovedFields()) old_paths.push_back(moved.old_path);
  for (const auto* descriptor :
       {LegacySacConfig::descriptor(), LegacyMethodConfig::descriptor()}) {
    const std::string part = descriptor == LegacySacConfig::descriptor() ? "sac." : "method.";
    for (int i = 0; i < descriptor->field_count(); ++i) {
      const std::string path = part + descriptor->field(i)->name();
      EXPECT_EQ(std::count(old_paths.begin(), old_paths.end(), path), 1) << path;
    }
  }
  ASSERT_OK_AND_ASSIGN(const RunConfig config, ReadRunConfig(R"pb(
    sac {
      hidden_sizes: [ 64, 32 ]
      tau: 0.01
      critic_learning_rate: 1e-3
      target_entropy: -3
      num_train_envs: 4
      batch_per_context: 7
      learning_starts: 300
      total_steps: 400
      context_warm_up: false
      terminal_on_truncation: true
      eval_every: 50
      eval_episodes: 3
      eval_side_by_side: 1
      representation_stride: 0
      env_threads: 2
      compiled_updates: false
      gemm_threads: 2
      diagnostics_every: 9
    }
    method {
      name: "dma_star_sh"
      context_use: CONTEXT_USE_SHARED_HYPERNETWORK
      encoder { mask_rate: 0.4 }
      adapter { bottleneck: 16 }
    }
  )pb"));
  EXPECT_EQ(config.name(), "dma_star_sh");
  const rl::SacConfig& sac = config.method().sac();
  EXPECT_THAT(sac.hidden_sizes(), ::testing::ElementsAre(64, 32));
  EXPECT_EQ(sac.tau(), 0.01);
  EXPECT_EQ(sac.critic_learning_rate(), 1e-3);
  EXPECT_EQ(sac.target_entropy(), -3);
  EXPECT_EQ(config.schedule().num_train_envs(), 4);
  EXPECT_EQ(config.schedule().batch_per_context(), 7);
  EXPECT_EQ(config.schedule().learning_starts(), 300);
  EXPECT_EQ(config.schedule().total_steps(), 400);
  EXPECT_FALSE(config.schedule().context_warm_up());
  EXPECT_TRUE(config.schedule().terminal_on_truncation());
  EXPECT_EQ(config.evaluation().every(), 50);
  EXPECT_EQ(config.evaluation().episodes(), 3);
  EXPECT_EQ(config.evaluation().side_by_side(), 1);
  EXPECT_TRUE(config.evaluation().has_representation_stride());
  EXPECT_EQ(config.execution().env_threads(), 2);
  EXPECT_FALSE(config.execution().compiled_updates());
  EXPECT_EQ(config.execution().gemm_threads(), 2);
  EXPECT_EQ(config.execution().diagnostics_every(), 9);
  EXPECT_EQ(config.method().context_use(), CONTEXT_USE_SHARED_HYPERNETWORK);
  EXPECT_EQ(config.method().encoder().mask_rate(), 0.4);
  EXPECT_EQ(config.method().adapter().bottleneck(), 16);
  // only what was set is set: an override stays an override
  EXPECT_FALSE(config.schedule().has_buffer_capacity());
  EXPECT_FALSE(sac.has_discount());
}

TEST(RunConfigTest, ABareOldSacConfigAndAnOldAmagoConfigConvert) {
  ASSERT_OK_AND_ASSIGN(const RunConfig bare, ReadRunConfig("total_steps: 20 tau: 0.5"));
  EXPECT_EQ(bare.schedule().total_steps(), 20);
  EXPECT_EQ(bare.method().sac().tau(), 0.5);
  EXPECT_FALSE(bare.has_name());
  ASSERT_OK_AND_ASSIGN(
      const RunConfig amago,
      ReadRunConfig("sac { learning_starts: 9 } method { name: 'amago' amago { window: 4 } }"));
  EXPECT_EQ(amago.name(), "amago");
  EXPECT_EQ(amago.amago().window(), 4);
  EXPECT_EQ(amago.schedule().learning_starts(), 9);
  // the old format accepted SAC's learner fields for Amago and ignored them
  EXPECT_THAT(ReadRunConfig("sac { tau: 0.5 } method { name: 'amago' amago { } }").status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("sac.tau is set in an Amago config")));
}

TEST(RunConfigTest, AnOldFieldInACurrentTextNamesWhatReplacedIt) {
  struct Case {
    const char* text;
    const char* message;
  };
  const Case cases[] = {
      {"total_steps: 5 method { encoder { } }", "`sac.total_steps` is `schedule.total_steps` now"},
      {"sac { total_steps: 5 } schedule { }", "`sac { ... }` is the old format"},
      {"name: 'dr' method { name: 'dr' }", "`method.name` is `name` now"},
      {"method { sac { eval_every: 3 } }", "`sac.eval_every` is `evaluation.every` now"},
      {"method { amago { } } schedule { }", "`method.amago` is `amago` now"},
  };
  for (const Case& c : cases) {
    EXPECT_THAT(ReadRunConfig(c.text).status(),
                StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr(c.message)))
        << c.text;
  }
  // an old text with a typo: the typo is named, read as the old format
  EXPECT_THAT(ReadRunConfig("total_steps: 10\nbogus_field: 3").status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       ::testing::AllOf(HasSubstr("line 2"), HasSubstr("bogus_field"),
                                        HasSubstr("read as the old format"))));
  // a field that never existed gets the parser's error alone
  EXPECT_THAT(ReadRunConfig("bogus: 1").status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       ::testing::AllOf(HasSubstr("line 1"), HasSubstr("bogus"),
                                        ::testing::Not(HasSubstr("now")))));
}

TEST(RunConfigTest, ValidationNamesTheField) {
  EXPECT_THAT(ParseRunConfig("schedule { total_steps: 1 }").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("RunConfig.name is empty")));
  EXPECT_THAT(ParseRunConfig("name: 'dr' schedule { num_train_envs: 0 }").status(),
              StatusIs(absl::StatusCode::kInvalidArgument,
                       HasSubstr("schedule.num_train_envs = 0")));
  EXPECT_THAT(ParseRunConfig("name: 'dr' method { sac { tau: 3 } }").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("SacConfig.tau = 3")));
  EXPECT_THAT(ParseRunConfig("name: 'amago' amago { num_critics: 0 }").status(),
              StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("num_critics")));
}

// A run's config_text from before the split and today's for the same run: one run (a state
// written by the older binary resumes; reports count them as one configuration).
TEST(RunConfigTest, TheKeyOfARunIsTheSameInEitherFormatAndIgnoresExecution) {
  const std::string old_text =
      "sac {\n  learning_starts: 300\n  total_steps: 60\n  gemm_threads: 2\n}\n"
      "method {\n  name: \"dr\"\n}\n";
  const std::string new_text =
      "name: \"dr\"\nschedule {\n  learning_starts: 300\n  total_steps: 60\n}\nmethod {\n}\n";
  EXPECT_EQ(RunConfigKey(old_text), RunConfigKey(new_text));
  EXPECT_EQ(RunConfigKey(new_text),
            RunConfigKey(absl::StrCat(new_text, "execution {\n  compiled_updates: false\n}\n")));
  EXPECT_NE(RunConfigKey(new_text), RunConfigKey("name: \"dr\"\nschedule {\n  total_steps: 60\n}\n"));
  EXPECT_EQ(RunConfigKey("not a config"), "not a config");
  // a default run as the binaries before the split wrote it, and as today's write it (empty
  // blocks spelled out): one configuration
  EXPECT_EQ(RunConfigKey("sac {\n}\nmethod {\n  name: \"dma_star_sh\"\n  encoder {\n"
                         "    mask_rate: 0.15\n  }\n}\n"),
            RunConfigKey("name: \"dma_star_sh\"\nmethod {\n  encoder {\n    mask_rate: 0.15\n"
                         "  }\n}\nschedule {\n}\nevaluation {\n}\n"));
}

TEST(RunConfigTest, TheReferenceCodePresetsHoldTheReferencesValues) {
  struct Preset {
    const char* file;
    double mask_rate;  // 0: no encoder
  };
  for (const Preset& preset :
       {Preset{"dr", 0.0}, Preset{"dma_star", 0.2}, Preset{"dma_star_sh", 0.4}}) {
    SCOPED_TRACE(preset.file);
    ASSERT_OK_AND_ASSIGN(std::string text,
                         ReadFile(absl::StrCat("contextual/presets/reference_code/",
                                               preset.file, ".pbtxt")));
    RunConfig config;
    ASSERT_OK(ParseTextProto(text, "RunConfig", &config));
    EXPECT_EQ(config.method().sac().critic_learning_rate(), 1e-3);
    EXPECT_EQ(config.method().sac().alpha_learning_rate(), 1e-3);
    EXPECT_TRUE(config.schedule().terminal_on_truncation());
    EXPECT_EQ(config.evaluation().episodes(), 5);
    EXPECT_EQ(config.method().has_encoder(), preset.mask_rate > 0);
    if (preset.mask_rate > 0) {
      EXPECT_EQ(config.method().encoder().mask_rate(), preset.mask_rate);
      EXPECT_EQ(config.method().encoder().lstm_summary(), LSTM_SUMMARY_HIDDEN);
    }
  }
}

}  // namespace
}  // namespace ctxrl::contextual
