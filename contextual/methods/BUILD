# The methods, one per file pair (docs/methods.md): each an rl::ContextMethod of SAC, or an agent
# of its own (Amago), that registers itself in its .cc (contextual/method_registry.h). Each
# method library is `alwayslink = 1`, so that a binary keeps its registration although nothing
# refers to it, and is listed in :all_methods (docs/adding_a_method.md).
package(default_visibility = ["//:__subpackages__"])

# Every method: what //contextual:registry links, and so every binary that names methods.
cc_library(
    name = "all_methods",
    deps = [
        ":amago",
        ":concat",
        ":decision_adapter",
        ":dr",
        ":inferred_context",
    ],
)

# DR registers rl::NoContextMethod; no code of its own
cc_library(
    name = "dr",
    srcs = ["dr.cc"],
    alwayslink = 1,
    deps = [
        "//contextual:method_config_cc_proto",
        "//contextual:method_registry",
        "//rl:context_method",
        "@com_google_absl//absl/status:statusor",
    ],
)

# Amago registers the agent of rl/amago/ (at the paper's size and reduced); no code of its own
cc_library(
    name = "amago",
    srcs = ["amago.cc"],
    alwayslink = 1,
    deps = [
        "//contextual:run_config_cc_proto",
        "//base:status_macros",
        "//contextual:method_config_cc_proto",
        "//contextual:method_registry",
        "//rl:agent",
        "//rl/amago:amago_agent",
        "//rl/amago:amago_config",
        "@com_google_absl//absl/status:statusor",
    ],
)

cc_library(
    name = "concat",
    srcs = ["concat.cc"],
    hdrs = ["concat.h"],
    alwayslink = 1,
    deps = [
        "//contextual:explicit_context",
        "//contextual:method_config_cc_proto",
        "//contextual:method_registry",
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
    alwayslink = 1,
    deps = [
        "//base:rng",
        "//contextual:explicit_context",
        "//contextual:method_config",
        "//contextual:method_config_cc_proto",
        "//contextual:method_registry",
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
    alwayslink = 1,
    deps = [
        "//autodiff/ops",
        "//base:rng",
        "//base:status_macros",
        "//contextual:context_encoder",
        "//contextual:dynamics_model",
        "//contextual:method_config",
        "//contextual:method_config_cc_proto",
        "//contextual:method_registry",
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
