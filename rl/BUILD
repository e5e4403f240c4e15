# Reinforcement learning: the multi-context replay buffer, SAC, the training loop.
package(default_visibility = ["//:__subpackages__"])

cc_library(
    name = "replay_buffer",
    srcs = ["replay_buffer.cc"],
    hdrs = ["replay_buffer.h"],
    deps = [
        "//base:check",
        "//base:rng",
        "//tensor",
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
