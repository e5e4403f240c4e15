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
