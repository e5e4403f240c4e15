# Cross-package and learning tests. Learning tests are size = "large", with a fixed seed and a
# bounded step budget (STYLE.md "Tests and benchmarks").
package(default_visibility = ["//:__subpackages__"])

cc_test(
    name = "sac_learns_cartpole_test",
    size = "large",
    srcs = ["sac_learns_cartpole_test.cc"],
    deps = [
        "//base:status_matchers",
        "//envs/mujoco:all_envs",
        "//envs:env",
        "//results:results_cc_proto",
        "//results:scoring",
        "//rl:trainer",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_test(
    name = "sac_learns_di_friction_test",
    size = "large",
    srcs = ["sac_learns_di_friction_test.cc"],
    deps = [
        "//base:status_matchers",
        "//envs:builtin_envs",
        "//results:results_cc_proto",
        "//results:scoring",
        "//rl:trainer",
        "@com_google_googletest//:gtest_main",
    ],
)
