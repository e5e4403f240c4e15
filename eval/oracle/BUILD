# The oracle ceiling of DI, DI-friction and ODE (docs/oracle.md): controllers told the true
# context, the trainer's evaluation protocol replayed for them, and //eval/oracle:oracle_aer.
package(default_visibility = ["//:__subpackages__"])

proto_library(
    name = "oracle_proto",
    srcs = ["oracle.proto"],
    deps = ["//results:results_proto"],
)

cc_proto_library(
    name = "oracle_cc_proto",
    deps = [":oracle_proto"],
)

cc_library(
    name = "controller",
    hdrs = ["controller.h"],
    deps = [
        "//envs:env",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/types:span",
    ],
)

cc_library(
    name = "double_integrator_oracle",
    srcs = ["double_integrator_oracle.cc"],
    hdrs = ["double_integrator_oracle.h"],
    deps = [
        ":controller",
        "//base:check",
        "//base:status_macros",
        "//envs:double_integrator",
        "//envs:env",
        "//eval/oracle/internal:convex_polygon",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "double_integrator_oracle_test",
    size = "small",
    srcs = ["double_integrator_oracle_test.cc"],
    deps = [
        ":double_integrator_oracle",
        "//base:status_matchers",
        "//envs:double_integrator",
        "//envs:env",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "ode_oracle",
    srcs = ["ode_oracle.cc"],
    hdrs = ["ode_oracle.h"],
    deps = [
        ":controller",
        "//base:check",
        "//base:status_macros",
        "//envs:env",
        "//envs:ode",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "ode_oracle_test",
    size = "small",
    srcs = ["ode_oracle_test.cc"],
    deps = [
        ":alternatives",
        ":ode_oracle",
        "//base:status_matchers",
        "//envs:env",
        "//envs:ode",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "alternatives",
    srcs = ["alternatives.cc"],
    hdrs = ["alternatives.h"],
    deps = [
        ":controller",
        ":double_integrator_oracle",
        ":ode_oracle",
        "//base:check",
        "//base:rng",
        "//base:status_macros",
        "//envs:double_integrator",
        "//envs:env",
        "//envs:ode",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/strings:str_format",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "alternatives_test",
    size = "small",
    srcs = ["alternatives_test.cc"],
    deps = [
        ":alternatives",
        ":controller",
        ":double_integrator_oracle",
        ":ode_oracle",
        "//base:status_matchers",
        "//envs:double_integrator",
        "//envs:env",
        "//envs:ode",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "evaluation",
    srcs = ["evaluation.cc"],
    hdrs = ["evaluation.h"],
    deps = [
        ":controller",
        "//base:rng",
        "//base:status_macros",
        "//envs:context_sets",
        "//envs:env",
        "//envs:registry",
        "//envs:vector_env",
        "//results:scoring",
        "//rl:trainer",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "evaluation_test",
    size = "small",
    srcs = ["evaluation_test.cc"],
    deps = [
        ":controller",
        ":evaluation",
        "//base:rng",
        "//base:status_matchers",
        "//envs:builtin_envs",
        "//envs:context_sets",
        "//envs:env",
        "//envs:fake_env",
        "//envs:vector_env",
        "@com_google_googletest//:gtest_main",
    ],
)

# The replicated seeding rule against rl::Train itself, episode for episode (a few tiny runs).
cc_test(
    name = "trainer_seeding_test",
    size = "small",
    srcs = ["trainer_seeding_test.cc"],
    deps = [
        ":alternatives",
        ":controller",
        ":evaluation",
        "//base:status_matchers",
        "//envs:builtin_envs",
        "//envs:context_sets",
        "//envs:env",
        "//results:results_cc_proto",
        "//rl:agent",
        "//rl:replay_buffer",
        "//rl:trainer",
        "//tensor",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "oracle",
    srcs = ["oracle.cc"],
    hdrs = ["oracle.h"],
    deps = [
        ":controller",
        ":double_integrator_oracle",
        ":evaluation",
        ":ode_oracle",
        ":oracle_cc_proto",
        "//base:status_macros",
        "//envs:context_sets",
        "//envs:env",
        "//results:results_cc_proto",
        "//rl:trainer",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "oracle_test",
    size = "small",
    srcs = ["oracle_test.cc"],
    deps = [
        ":evaluation",
        ":oracle",
        ":oracle_cc_proto",
        "//base:status_matchers",
        "//envs:builtin_envs",
        "//envs:context_sets",
        "//results:results_cc_proto",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "oracle_scores",
    srcs = ["oracle_scores.cc"],
    hdrs = ["oracle_scores.h"],
    deps = [
        ":oracle_cc_proto",
        "//base:file_io",
        "//base:status_macros",
        "//base:text_proto",
        "//results:scoring",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "oracle_scores_test",
    size = "small",
    srcs = ["oracle_scores_test.cc"],
    deps = [
        ":oracle_cc_proto",
        ":oracle_scores",
        "//base:file_io",
        "//base:status_matchers",
        "//results:results_cc_proto",
        "@com_google_absl//absl/status",
        "@com_google_googletest//:gtest_main",
    ],
)

# bazel run //eval/oracle:oracle_aer -- --out=$PWD/eval/reproduction/oracle.txtpb
cc_binary(
    name = "oracle_aer",
    srcs = ["oracle_aer_main.cc"],
    deps = [
        ":alternatives",
        ":controller",
        ":double_integrator_oracle",
        ":evaluation",
        ":ode_oracle",
        ":oracle",
        ":oracle_cc_proto",
        ":oracle_scores",
        "//base:command_line",
        "//base:file_io",
        "//base:status_macros",
        "//envs:builtin_envs",
        "//envs:context_sets",
        "//envs:env",
        "//envs:ode",
        "//envs:registry",
        "//results:scoring",
        "@com_google_absl//absl/flags:flag",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/strings:str_format",
    ],
)

# The binary's exit codes and output file (bad input: 2, nothing written).
sh_test(
    name = "oracle_aer_test",
    size = "small",
    srcs = ["oracle_aer_test.sh"],
    args = ["$(location :oracle_aer)"],
    data = [":oracle_aer"],
)
