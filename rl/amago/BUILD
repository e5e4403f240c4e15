# The recurrent Amago-style baseline (docs/methods.md, "Amago"): AMAGO-2's agent on a shared
# GRU backbone, as an rl::Agent for the training loop.
package(default_visibility = ["//:__subpackages__"])

# the AmagoConfig presets, read by contextual/registry_test (the reduced preset's twin)
exports_files(glob(["presets/*.pbtxt"]))

proto_library(
    name = "amago_config_proto",
    srcs = ["amago_config.proto"],
)

cc_proto_library(
    name = "amago_config_cc_proto",
    deps = [":amago_config_proto"],
)

cc_library(
    name = "amago_config",
    srcs = ["amago_config.cc"],
    hdrs = ["amago_config.h"],
    deps = [
        ":amago_config_cc_proto",
        "//base:status_macros",
        "//envs:context_sets",
        "//base:text_proto",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "amago_config_test",
    size = "small",
    srcs = ["amago_config_test.cc"],
    data = glob(["presets/*.pbtxt"]),
    deps = [
        ":amago_config",
        "//base:file_io",
        "//base:status_matchers",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "input_norm",
    srcs = ["input_norm.cc"],
    hdrs = ["input_norm.h"],
    deps = [
        "//base:check",
        "//nn:parameter_set",
        "//tensor",
    ],
)

cc_test(
    name = "input_norm_test",
    size = "small",
    srcs = ["input_norm_test.cc"],
    deps = [
        ":input_norm",
        "//tensor",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "two_hot",
    srcs = ["two_hot.cc"],
    hdrs = ["two_hot.h"],
    deps = [
        "//autodiff:var",
        "//autodiff/ops",
        "//base:check",
        "//tensor",
        "@eigen",
    ],
)

cc_test(
    name = "two_hot_test",
    size = "small",
    srcs = ["two_hot_test.cc"],
    deps = [
        ":two_hot",
        "//autodiff:gradient_check",
        "//autodiff:var",
        "//autodiff/ops",
        "//base:rng",
        "//tensor",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "popart",
    srcs = ["popart.cc"],
    hdrs = ["popart.h"],
    deps = [
        "//base:check",
        "//nn:parameter_set",
        "//tensor",
    ],
)

cc_test(
    name = "popart_test",
    size = "small",
    srcs = ["popart_test.cc"],
    deps = [
        ":popart",
        "//base:rng",
        "//tensor",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "backbone",
    srcs = ["backbone.cc"],
    hdrs = ["backbone.h"],
    deps = [
        ":amago_config",
        ":amago_config_cc_proto",
        "//autodiff:var",
        "//autodiff/ops:activation",
        "//autodiff/ops:arithmetic",
        "//autodiff/ops:shape",
        "//base:check",
        "//base:rng",
        "//nn:gru",
        "//nn:linear",
        "//nn:mlp",
        "//nn:normalization",
        "//nn:parameter_set",
    ],
)

cc_test(
    name = "backbone_test",
    size = "small",
    srcs = ["backbone_test.cc"],
    deps = [
        ":amago_config_cc_proto",
        ":backbone",
        "//autodiff:var",
        "//autodiff/ops",
        "//base:rng",
        "//tensor",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "actor",
    srcs = ["actor.cc"],
    hdrs = ["actor.h"],
    deps = [
        ":amago_config",
        ":amago_config_cc_proto",
        "//autodiff:var",
        "//autodiff/ops",
        "//base:check",
        "//base:rng",
        "//nn:mlp",
        "//nn:parameter_set",
        "//rl:tanh_gaussian",
        "//tensor",
    ],
)

cc_test(
    name = "actor_test",
    size = "small",
    srcs = ["actor_test.cc"],
    deps = [
        ":actor",
        "//autodiff:gradient_check",
        "//autodiff:var",
        "//autodiff/ops",
        "//base:rng",
        "//tensor",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "critic_ensemble",
    srcs = ["critic_ensemble.cc"],
    hdrs = ["critic_ensemble.h"],
    deps = [
        ":amago_config",
        ":amago_config_cc_proto",
        ":two_hot",
        "//autodiff:var",
        "//autodiff/ops",
        "//base:check",
        "//base:rng",
        "//nn:parameter_set",
        "//tensor",
    ],
)

cc_test(
    name = "critic_ensemble_test",
    size = "small",
    srcs = ["critic_ensemble_test.cc"],
    deps = [
        ":amago_config_cc_proto",
        ":critic_ensemble",
        ":td_target",
        ":two_hot",
        "//autodiff:gradient_check",
        "//autodiff:var",
        "//autodiff/ops",
        "//base:rng",
        "//nn:adam",
        "//nn:loss_step",
        "//nn:polyak",
        "//tensor",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "td_target",
    srcs = ["td_target.cc"],
    hdrs = ["td_target.h"],
    deps = [
        ":amago_config_cc_proto",
        "//base:check",
        "//base:rng",
        "//tensor",
    ],
)

cc_test(
    name = "td_target_test",
    size = "small",
    srcs = ["td_target_test.cc"],
    deps = [
        ":td_target",
        "//base:rng",
        "//tensor",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "sequence_inputs",
    srcs = ["sequence_inputs.cc"],
    hdrs = ["sequence_inputs.h"],
    deps = [
        "//base:check",
        "//rl:replay_buffer",
        "//tensor",
    ],
)

cc_test(
    name = "sequence_inputs_test",
    size = "small",
    srcs = ["sequence_inputs_test.cc"],
    deps = [
        ":sequence_inputs",
        "//base:rng",
        "//rl:acting_windows",
        "//rl:replay_buffer",
        "//tensor",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "exploration",
    srcs = ["exploration.cc"],
    hdrs = ["exploration.h"],
    deps = [
        ":amago_config_cc_proto",
        "//base:check",
        "//base:rng",
        "//tensor",
    ],
)

cc_test(
    name = "exploration_test",
    size = "small",
    srcs = ["exploration_test.cc"],
    deps = [
        ":amago_config_cc_proto",
        ":exploration",
        "//base:rng",
        "//tensor",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "amago_losses",
    srcs = ["amago_losses.cc"],
    hdrs = ["amago_losses.h"],
    deps = [
        ":actor",
        ":amago_config_cc_proto",
        ":backbone",
        ":critic_ensemble",
        ":two_hot",
        "//autodiff:var",
        "//autodiff/ops",
        "//base:check",
        "//tensor",
    ],
)

cc_library(
    name = "amago_agent",
    srcs = ["amago_agent.cc"],
    hdrs = ["amago_agent.h"],
    deps = [
        ":actor",
        ":amago_config",
        ":amago_config_cc_proto",
        ":amago_losses",
        ":backbone",
        ":critic_ensemble",
        ":exploration",
        ":input_norm",
        ":popart",
        ":sequence_inputs",
        ":td_target",
        ":two_hot",
        "//autodiff:var",
        "//base:check",
        "//base:rng",
        "//base:status_macros",
        "//nn:adam",
        "//nn:checkpoint",
        "//nn:grad_clip",
        "//nn:named_step",
        "//nn:parameter_set",
        "//nn:polyak",
        "//rl:check_finite",
        "//rl:agent",
        "//rl:replay_buffer",
        "//tensor",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "amago_agent_test",
    size = "small",
    srcs = ["amago_agent_test.cc"],
    deps = [
        ":amago_agent",
        ":amago_config",
        ":amago_config_cc_proto",
        "//base:rng",
        "//base:status_matchers",
        "//rl:acting_windows",
        "//rl:agent",
        "//rl:replay_buffer",
        "//tensor",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_binary(
    name = "amago_update_benchmark",
    testonly = True,
    srcs = ["amago_update_benchmark.cc"],
    data = ["presets/amago2_reduced.pbtxt"],
    tags = ["benchmark"],
    deps = [
        "//base:file_io",
        ":amago_agent",
        ":amago_config",
        ":amago_config_cc_proto",
        "//base:rng",
        "//rl:agent",
        "//rl:replay_buffer",
        "//tensor",
        "//tensor:gemm",
        "//tensor:gemm_counters",
        "//tensor:random",
        "@com_github_google_benchmark//:benchmark_main",
    ],
)
