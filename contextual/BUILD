# Context methods (docs/methods.md): how context reaches the SAC agent — the method configs,
# the explicit context of aware methods, the registry of methods with their presets, and the
# training CLI that names them. The methods themselves are contextual/methods/.
load("//base:fuzzing.bzl", "ctxrl_fuzz_test")

package(default_visibility = ["//:__subpackages__"])

proto_library(
    name = "method_config_proto",
    srcs = ["method_config.proto"],
    deps = ["//rl:sac_config_proto"],
)

cc_proto_library(
    name = "method_config_cc_proto",
    deps = [":method_config_proto"],
)

cc_library(
    name = "method_config",
    srcs = ["method_config.cc"],
    hdrs = ["method_config.h"],
    deps = [
        ":method_config_cc_proto",
        "//base:status_macros",
        "//base:text_proto",
        "//rl:sac_config",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

proto_library(
    name = "run_config_proto",
    srcs = ["run_config.proto"],
    deps = [
        ":method_config_proto",
        "//rl:trainer_config_proto",
        "//rl/amago:amago_config_proto",
    ],
)

cc_proto_library(
    name = "run_config_cc_proto",
    deps = [":run_config_proto"],
)

proto_library(
    name = "legacy_run_config_proto",
    srcs = ["legacy_run_config.proto"],
    deps = [
        ":method_config_proto",
        "//rl/amago:amago_config_proto",
    ],
)

cc_proto_library(
    name = "legacy_run_config_cc_proto",
    deps = [":legacy_run_config_proto"],
)

cc_library(
    name = "legacy_run_config",
    srcs = ["legacy_run_config.cc"],
    hdrs = ["legacy_run_config.h"],
    # the readers of config texts: contextual/run_config.h, and eval/sweep.h for old sweeps
    visibility = [
        ":__pkg__",
        "//eval:__pkg__",
    ],
    deps = [
        ":legacy_run_config_cc_proto",
        ":run_config_cc_proto",
        "//base:check",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_protobuf//:protobuf",
    ],
)

cc_library(
    name = "run_config",
    srcs = ["run_config.cc"],
    hdrs = ["run_config.h"],
    deps = [
        ":legacy_run_config",
        ":method_config",
        ":run_config_cc_proto",
        "//base:status_macros",
        "//base:text_proto",
        "//rl:trainer_config",
        "//rl:trainer_config_cc_proto",
        "//rl/amago:amago_config",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_protobuf//:protobuf",
    ],
)

cc_test(
    name = "run_config_test",
    size = "small",
    srcs = ["run_config_test.cc"],
    data = glob([
        "presets/**/*.pbtxt",
        "fuzz/run_config/*.textproto",
    ]),
    deps = [
        ":legacy_run_config",
        ":legacy_run_config_cc_proto",
        ":run_config",
        "//base:file_io",
        "//base:status_matchers",
        "//base:text_proto",
        "@com_google_absl//absl/strings",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_test(
    name = "method_config_test",
    size = "small",
    srcs = ["method_config_test.cc"],
    data = glob(["presets/reference_code/*.pbtxt"]),
    deps = [
        ":method_config",
        "//base:file_io",
        "//base:status_matchers",
        "@com_google_absl//absl/strings",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "explicit_context",
    srcs = ["explicit_context.cc"],
    hdrs = ["explicit_context.h"],
    deps = [
        ":method_config_cc_proto",
        "//base:check",
        "//envs:context_sets",
        "//tensor",
    ],
)

cc_test(
    name = "explicit_context_test",
    size = "small",
    srcs = ["explicit_context_test.cc"],
    deps = [
        ":explicit_context",
        "//base:status_matchers",
        "//envs:context_sets",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "context_encoder",
    srcs = ["context_encoder.cc"],
    hdrs = ["context_encoder.h"],
    deps = [
        ":method_config_cc_proto",
        "//autodiff:var",
        "//autodiff/ops",
        "//base:check",
        "//base:rng",
        "//nn:linear",
        "//nn:lstm",
        "//nn:normalization",
        "//nn:parameter_set",
        "//nn:window",
        "//rl:replay_buffer",
        "//tensor",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "context_encoder_test",
    size = "small",
    srcs = ["context_encoder_test.cc"],
    deps = [
        ":context_encoder",
        ":method_config_cc_proto",
        "//autodiff/ops",
        "//base:rng",
        "//rl:replay_buffer",
        "//tensor",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "dynamics_model",
    srcs = ["dynamics_model.cc"],
    hdrs = ["dynamics_model.h"],
    deps = [
        ":method_config",
        ":method_config_cc_proto",
        "//autodiff:var",
        "//autodiff/ops",
        "//base:rng",
        "//nn:adapted_mlp",
        "//nn:adapter",
        "//nn:hypernetwork",
        "//nn:parameter_set",
    ],
)

# contextual/presets/*.pbtxt as C++ initialisers {"name", R"pbtxt(text)pbtxt"}, one per line
genrule(
    name = "embedded_presets",
    srcs = glob(["presets/*.pbtxt"]),
    outs = ["embedded_presets.inc"],
    cmd = "for f in $(SRCS); do " +
          "printf '{\"%s\", R\"pbtxt(' \"$$(basename $$f .pbtxt)\"; cat $$f; printf ')pbtxt\"},\\n'; " +
          "done > $@",
)

# The registration API the methods of contextual/methods/ register themselves with
cc_library(
    name = "method_registry",
    srcs = ["method_registry.cc"],
    hdrs = ["method_registry.h"],
    deps = [
        ":run_config_cc_proto",
        ":method_config_cc_proto",
        "//base:check",
        "//rl:agent",
        "//rl:context_method",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "method_registry_test",
    size = "small",
    srcs = ["method_registry_test.cc"],
    deps = [
        ":run_config_cc_proto",
        ":method_config_cc_proto",
        ":method_registry",
        "//rl:agent",
        "//rl:context_method",
        "@com_google_absl//absl/status:statusor",
        "@com_google_googletest//:gtest_main",
    ],
)

# The methods by name, with their presets; links every method (contextual/methods:all_methods)
cc_library(
    name = "registry",
    srcs = [
        "registry.cc",
        ":embedded_presets",
    ],
    hdrs = ["registry.h"],
    deps = [
        ":run_config",
        ":method_config",
        ":method_config_cc_proto",
        ":method_registry",
        "//base:status_macros",
        "//contextual/methods:all_methods",
        "//rl:agent",
        "//rl:context_method",
        "//rl:sac_agent",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "registry_test",
    size = "small",
    srcs = ["registry_test.cc"],
    data = glob(["presets/*.pbtxt"]) + ["//rl/amago:presets/amago2_reduced.pbtxt"],
    deps = [
        ":registry",
        "//base:file_io",
        "//rl/amago:amago_config",
        "//rl/amago:amago_config_cc_proto",
        "//base:status_matchers",
        "//envs:context_sets",
        "//rl:agent",
        "//rl:sac_config",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_binary(
    name = "train",
    srcs = ["train_main.cc"],
    data = glob(["presets/reference_code/*.pbtxt"]),
    deps = [
        ":registry",
        ":run_config",
        ":run_config_cc_proto",
        "//base:command_line",
        "//base:file_io",
        "//base:status_macros",
        "//base:text_proto",
        "//envs:builtin_envs",
        "//envs:env",
        "//envs/mujoco:all_envs",
        "//results:results_io",
        "//rl:sac_config",
        "//rl:trainer",
        "@com_google_absl//absl/flags:flag",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
    ],
)

# A method defined in the test alone registers itself, is listed, and trains through rl::Train
cc_test(
    name = "toy_method_test",
    size = "small",
    srcs = ["toy_method_test.cc"],
    deps = [
        ":run_config_cc_proto",
        ":method_config_cc_proto",
        ":method_registry",
        ":registry",
        "//autodiff:var",
        "//base:status_matchers",
        "//envs:builtin_envs",
        "//envs:context_sets",
        "//results:results_cc_proto",
        "//rl:context_method",
        "//rl:replay_buffer",
        "//rl:trainer",
        "//tensor",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/types:span",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_test(
    name = "method_contract_test",
    size = "small",
    srcs = ["method_contract_test.cc"],
    deps = [
        ":method_config_cc_proto",
        ":registry",
        "//base:file_io",
        "//base:rng",
        "//base:status_matchers",
        "//envs:context_sets",
        "//rl:context_method",
        "//rl:replay_buffer",
        "//rl:sac",
        "//tensor",
        "//tensor:gemm",
        "//tensor:random",
        "@com_google_absl//absl/strings",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_binary(
    name = "method_update_benchmark",
    testonly = True,
    srcs = ["method_update_benchmark.cc"],
    tags = ["benchmark"],
    deps = [
        ":method_config_cc_proto",
        ":registry",
        "//base:rng",
        "//envs:context_sets",
        "//rl:context_method",
        "//rl:replay_buffer",
        "//rl:sac",
        "//tensor:gemm",
        "//tensor:gemm_counters",
        "//tensor:random",
        "@com_github_google_benchmark//:benchmark",
    ],
)

# The training CLI's config text: parse, validate, print back, build (base/fuzzing.bzl)
ctxrl_fuzz_test(
    name = "run_config_fuzz_test",
    srcs = ["run_config_fuzz_test.cc"],
    corpus = "fuzz/run_config",
    deps = [
        ":run_config",
        ":registry",
        "//base:check",
        "//base:text_proto",
        "@com_google_absl//absl/status",
    ],
)
