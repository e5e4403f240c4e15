# The context methods, one per file pair (docs/methods.md). Each is an rl::ContextMethod.
package(default_visibility = ["//:__subpackages__"])

cc_library(
    name = "concat",
    srcs = ["concat.cc"],
    hdrs = ["concat.h"],
    deps = [
        "//contextual:explicit_context",
        "//contextual:method_config_cc_proto",
        "//rl:context_method",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "concat_test",
    size = "small",
    srcs = ["concat_test.cc"],
    deps = [
        ":concat",
        "//base:status_matchers",
        "//envs:context_sets",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "decision_adapter",
    srcs = ["decision_adapter.cc"],
    hdrs = ["decision_adapter.h"],
    deps = [
        "//base:rng",
        "//contextual:explicit_context",
        "//contextual:method_config",
        "//contextual:method_config_cc_proto",
        "//nn:adapter",
        "//nn:hypernetwork",
        "//rl:context_method",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "decision_adapter_test",
    size = "small",
    srcs = ["decision_adapter_test.cc"],
    deps = [
        ":decision_adapter",
        "//base:rng",
        "//base:status_matchers",
        "//envs:context_sets",
        "//nn:adapted_mlp",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "inferred_context",
    srcs = ["inferred_context.cc"],
    hdrs = ["inferred_context.h"],
    deps = [
        "//autodiff/ops",
        "//base:rng",
        "//base:status_macros",
        "//contextual:context_encoder",
        "//contextual:dynamics_model",
        "//contextual:method_config",
        "//contextual:method_config_cc_proto",
        "//envs:context_sets",
        "//nn:adam",
        "//nn:adapter",
        "//nn:hypernetwork",
        "//nn:named_step",
        "//nn:polyak",
        "//rl:check_finite",
        "//rl:context_method",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "inferred_context_test",
    size = "small",
    srcs = ["inferred_context_test.cc"],
    deps = [
        ":inferred_context",
        "//base:rng",
        "//base:status_matchers",
        "//envs:context_sets",
        "//nn:adapter",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)
