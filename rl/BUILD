# Reinforcement learning: the multi-context replay buffer, SAC, the training loop.
package(default_visibility = ["//:__subpackages__"])

proto_library(
    name = "replay_state_proto",
    srcs = ["replay_state.proto"],
)

cc_proto_library(
    name = "replay_state_cc_proto",
    deps = [":replay_state_proto"],
)

cc_library(
    name = "check_finite",
    hdrs = ["check_finite.h"],
    visibility = ["//visibility:public"],
    deps = [
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
    ],
)

cc_library(
    name = "tanh_gaussian",
    srcs = ["tanh_gaussian.cc"],
    hdrs = ["tanh_gaussian.h"],
    visibility = ["//visibility:public"],
    deps = [
        "//autodiff:var",
        "//autodiff/ops",
        "//base:check",
        "//tensor",
    ],
)

cc_test(
    name = "tanh_gaussian_test",
    size = "small",
    srcs = ["tanh_gaussian_test.cc"],
    deps = [
        ":tanh_gaussian",
        "//autodiff:var",
        "//tensor",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "replay_buffer",
    srcs = ["replay_buffer.cc"],
    hdrs = ["replay_buffer.h"],
    deps = [
        ":replay_state_cc_proto",
        "//base:check",
        "//base:rng",
        "//base:status_macros",
        "//tensor",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "replay_buffer_test",
    size = "small",
    srcs = ["replay_buffer_test.cc"],
    deps = [
        ":replay_buffer",
        "//base:rng",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_binary(
    name = "replay_buffer_benchmark",
    testonly = True,
    srcs = ["replay_buffer_benchmark.cc"],
    tags = ["benchmark"],
    deps = [
        ":replay_buffer",
        "//base:rng",
        "@com_github_google_benchmark//:benchmark_main",
    ],
)

proto_library(
    name = "sac_config_proto",
    srcs = ["sac_config.proto"],
)

cc_proto_library(
    name = "sac_config_cc_proto",
    deps = [":sac_config_proto"],
)

cc_library(
    name = "sac_config",
    srcs = ["sac_config.cc"],
    hdrs = ["sac_config.h"],
    deps = [
        ":sac_config_cc_proto",
        "//base:status_macros",
        "//base:text_proto",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

proto_library(
    name = "trainer_config_proto",
    srcs = ["trainer_config.proto"],
)

cc_proto_library(
    name = "trainer_config_cc_proto",
    deps = [":trainer_config_proto"],
)

cc_library(
    name = "trainer_config",
    srcs = ["trainer_config.cc"],
    hdrs = ["trainer_config.h"],
    deps = [
        ":trainer_config_cc_proto",
        "//base:text_proto",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "trainer_config_test",
    size = "small",
    srcs = ["trainer_config_test.cc"],
    deps = [
        ":trainer_config",
        "//base:status_matchers",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_test(
    name = "sac_config_test",
    size = "small",
    srcs = ["sac_config_test.cc"],
    deps = [
        ":sac_config",
        "//base:text_proto",
        "//base:status_matchers",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "context_method",
    hdrs = ["context_method.h"],
    deps = [
        ":replay_buffer",
        ":sac_config_cc_proto",
        "//autodiff:var",
        "//base:rng",
        "//envs:context_sets",
        "//nn:adam",
        "//nn:adapter",
        "//nn:parameter_set",
        "//tensor",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/types:span",
    ],
)

cc_library(
    name = "acting_windows",
    srcs = ["acting_windows.cc"],
    hdrs = ["acting_windows.h"],
    deps = [
        ":replay_buffer",
        ":replay_state_cc_proto",
        "//base:check",
        "//tensor",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "acting_windows_test",
    size = "small",
    srcs = ["acting_windows_test.cc"],
    deps = [
        ":acting_windows",
        ":replay_buffer",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "sac_losses",
    srcs = ["sac_losses.cc"],
    hdrs = ["sac_losses.h"],
    deps = [
        ":context_method",
        ":tanh_gaussian",
        "//autodiff:var",
        "//autodiff/ops",
        "//base:check",
        "//nn:adapted_mlp",
        "//tensor",
    ],
)

cc_library(
    name = "sac",
    srcs = ["sac.cc"],
    hdrs = ["sac.h"],
    deps = [
        ":check_finite",
        ":context_method",
        ":replay_buffer",
        ":sac_config",
        ":sac_config_cc_proto",
        ":sac_losses",
        ":tanh_gaussian",
        "//autodiff/ops",
        "//autodiff:var",
        "//base:check",
        "//base:rng",
        "//base:status_macros",
        "//nn:adam",
        "//nn:adapted_mlp",
        "//nn:checkpoint",
        "//nn:named_step",
        "//nn:parameter_set",
        "//nn:polyak",
        "//nn:term_steps",
        "//tensor",
        "//tensor:gemm",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "sac_test",
    size = "small",
    srcs = ["sac_test.cc"],
    deps = [
        ":replay_buffer",
        ":sac",
        ":sac_config",
        "//autodiff/ops",
        "//base:rng",
        "//base:status_matchers",
        "//tensor",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_binary(
    name = "sac_benchmark",
    testonly = True,
    srcs = ["sac_benchmark.cc"],
    tags = ["benchmark"],
    deps = [
        ":replay_buffer",
        ":sac",
        ":sac_config_cc_proto",
        ":trainer",
        "//base:heap_counter",
        "//base:rng",
        "//envs/mujoco:all_envs",
        "//envs:builtin_envs",
        "//tensor",
        "//tensor:gemm",
        "//tensor:gemm_counters",
        "//tensor:random",
        "@com_github_google_benchmark//:benchmark_main",
    ],
)

cc_library(
    name = "agent",
    srcs = ["agent.cc"],
    hdrs = ["agent.h"],
    deps = [
        ":context_method",
        ":replay_buffer",
        "//base:file_io",
        "//base:status_macros",
        "//tensor",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_library(
    name = "sac_agent",
    srcs = ["sac_agent.cc"],
    hdrs = ["sac_agent.h"],
    deps = [
        ":agent",
        ":context_method",
        ":sac",
        ":sac_config",
        "//base:status_macros",
    ],
)

proto_library(
    name = "run_state_proto",
    srcs = ["run_state.proto"],
    deps = [
        ":replay_state_proto",
        "//nn:checkpoint_proto",
        "//results:results_proto",
    ],
)

cc_proto_library(
    name = "run_state_cc_proto",
    deps = [":run_state_proto"],
)

cc_library(
    name = "diagnostics_csv",
    srcs = ["diagnostics_csv.cc"],
    hdrs = ["diagnostics_csv.h"],
    deps = [
        ":agent",
        "//base:file_io",
        "//base:status_macros",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/strings:str_format",
    ],
)

cc_test(
    name = "diagnostics_csv_test",
    size = "small",
    srcs = ["diagnostics_csv_test.cc"],
    deps = [
        ":diagnostics_csv",
        "//base:file_io",
        "//base:status_matchers",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "acting_env",
    srcs = ["acting_env.cc"],
    hdrs = ["acting_env.h"],
    deps = [
        ":acting_windows",
        ":agent",
        ":replay_buffer",
        "//base:check",
        "//base:rng",
        "//base:status_macros",
        "//envs:context_sets",
        "//envs:env",
        "//envs:vector_env",
        "//tensor",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "acting_env_test",
    size = "small",
    srcs = ["acting_env_test.cc"],
    deps = [
        ":acting_env",
        ":agent",
        ":replay_buffer",
        "//base:rng",
        "//base:status_matchers",
        "//envs:builtin_envs",
        "//envs:context_sets",
        "//envs:vector_env",
        "//tensor",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "evaluator",
    srcs = ["evaluator.cc"],
    hdrs = ["evaluator.h"],
    deps = [
        ":acting_env",
        ":agent",
        ":replay_buffer",
        ":trainer_config_cc_proto",
        "//base:rng",
        "//base:status_macros",
        "//envs:context_sets",
        "//envs:env",
        "//envs:vector_env",
        "//results:results_cc_proto",
        "//tensor",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
    ],
)

cc_test(
    name = "evaluator_test",
    size = "small",
    srcs = ["evaluator_test.cc"],
    deps = [
        ":agent",
        ":evaluator",
        ":replay_buffer",
        ":trainer_config_cc_proto",
        "//base:status_matchers",
        "//envs:builtin_envs",
        "//envs:context_sets",
        "//envs:env",
        "//envs:registry",
        "//results:results_cc_proto",
        "//tensor",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "run_state_store",
    srcs = ["run_state_store.cc"],
    hdrs = ["run_state_store.h"],
    deps = [
        ":acting_env",
        ":agent",
        ":replay_buffer",
        ":run_state_cc_proto",
        "//base:checksummed_file",
        "//base:file_lock",
        "//base:rng",
        "//base:status_macros",
        "//envs:vector_env",
        "//results:results_cc_proto",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "run_state_store_test",
    size = "small",
    srcs = ["run_state_store_test.cc"],
    deps = [
        ":acting_env",
        ":agent",
        ":replay_buffer",
        ":run_state_cc_proto",
        ":run_state_store",
        ":trainer_config",
        "//base:file_io",
        "//base:file_lock",
        "//base:rng",
        "//base:status_matchers",
        "//envs:builtin_envs",
        "//envs:context_sets",
        "//envs:vector_env",
        "//results:results_cc_proto",
        "//tensor",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "trainer",
    srcs = ["trainer.cc"],
    hdrs = ["trainer.h"],
    deps = [
        ":acting_env",
        ":agent",
        ":context_method",
        ":diagnostics_csv",
        ":evaluator",
        ":replay_buffer",
        ":run_state_cc_proto",
        ":run_state_store",
        ":sac_agent",
        ":sac_config",
        ":trainer_config",
        ":trainer_config_cc_proto",
        ":sac_config_cc_proto",
        "//base:check",
        "//base:file_io",
        "//base:progress",
        "//base:rng",
        "//base:status_macros",
        "//envs:context_sets",
        "//envs:env",
        "//envs:vector_env",
        "//results:results_cc_proto",
        "//results:run_printing",
        "//tensor",
        "//tensor:gemm",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/strings:str_format",
    ],
)

cc_test(
    name = "trainer_test",
    size = "medium",  # a dozen short runs (resuming); ~10x slower under ASan
    srcs = ["trainer_test.cc"],
    deps = [
        ":context_method",
        ":sac_config",
        ":trainer",
        "//autodiff:var",
        "//base:file_io",
        "//base:file_lock",
        "//base:status_matchers",
        "//envs:builtin_envs",
        "//envs:env",
        "//results:results_cc_proto",
        "@com_google_googletest//:gtest_main",
    ],
)

# The training CLI names methods, so it sits above contextual/ (docs/architecture.md); this
# alias keeps `bazel run //rl:train` working.
alias(
    name = "train",
    actual = "//contextual:train",
)
