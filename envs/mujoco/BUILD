# MuJoCo 2.2.2 contextual environments (docs/environments.md): cartpole, ball_in_cup, walker,
# reacher_easy, reacher_hard, cheetah_run, walker2d and hopper, with our own MJCF files beside the
# code (Bazel `data`, read through runfiles). Each env library registers itself (envs/registry.h),
# hence `alwayslink = 1`; :all_envs links them all.
package(default_visibility = ["//:__subpackages__"])

cc_library(
    name = "model",
    srcs = ["model.cc"],
    hdrs = ["model.h"],
    deps = [
        "//base:check",
        "@bazel_tools//tools/cpp/runfiles",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@mujoco",
    ],
)

cc_test(
    name = "model_test",
    size = "small",
    srcs = ["model_test.cc"],
    data = ["cartpole.xml"],
    deps = [
        ":model",
        "//base:status_matchers",
        "@com_google_googletest//:gtest_main",
        "@mujoco",
    ],
)

cc_library(
    name = "tolerance",
    srcs = ["tolerance.cc"],
    hdrs = ["tolerance.h"],
    deps = ["//base:check"],
)

cc_test(
    name = "tolerance_test",
    size = "small",
    srcs = ["tolerance_test.cc"],
    deps = [
        ":tolerance",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "mujoco_env",
    srcs = ["mujoco_env.cc"],
    hdrs = ["mujoco_env.h"],
    deps = [
        ":model",
        "//base:check",
        "//base:rng",
        "//base:status_macros",
        "//envs:env",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
        "@mujoco",
    ],
)

cc_library(
    name = "cartpole",
    srcs = ["cartpole.cc"],
    hdrs = ["cartpole.h"],
    data = ["cartpole.xml"],
    alwayslink = 1,
    deps = [
        ":model",
        ":mujoco_env",
        ":tolerance",
        "//base:check",
        "//base:rng",
        "//base:status_macros",
        "//envs:env",
        "//envs:registry",
        "//envs/mujoco/internal:mjcf_edit",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
        "@mujoco",
    ],
)

cc_test(
    name = "cartpole_test",
    size = "small",
    srcs = ["cartpole_test.cc"],
    deps = [
        ":cartpole",
        ":model",
        "//base:check",
        "//base:status_matchers",
        "//envs:env",
        "//envs:registry",
        "@com_google_googletest//:gtest_main",
        "@mujoco",
    ],
)

cc_library(
    name = "walker",
    srcs = ["walker.cc"],
    hdrs = ["walker.h"],
    data = ["walker.xml"],
    alwayslink = 1,
    deps = [
        ":model",
        ":mujoco_env",
        ":tolerance",
        "//base:check",
        "//base:rng",
        "//base:status_macros",
        "//envs:env",
        "//envs:registry",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
        "@mujoco",
    ],
)

cc_test(
    name = "walker_test",
    size = "small",
    srcs = ["walker_test.cc"],
    deps = [
        ":model",
        ":walker",
        "//base:check",
        "//base:rng",
        "//base:status_matchers",
        "//envs:env",
        "//envs:registry",
        "@com_google_googletest//:gtest_main",
        "@mujoco",
    ],
)

cc_library(
    name = "ball_in_cup",
    srcs = ["ball_in_cup.cc"],
    hdrs = ["ball_in_cup.h"],
    data = ["ball_in_cup.xml"],
    alwayslink = 1,
    deps = [
        ":model",
        ":mujoco_env",
        "//base:check",
        "//base:rng",
        "//base:status_macros",
        "//envs:env",
        "//envs:registry",
        "//envs/mujoco/internal:mjcf_edit",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
        "@mujoco",
    ],
)

cc_test(
    name = "ball_in_cup_test",
    size = "small",
    srcs = ["ball_in_cup_test.cc"],
    deps = [
        ":ball_in_cup",
        ":model",
        ":model_ids",
        "//base:check",
        "//base:rng",
        "//base:status_matchers",
        "//envs:env",
        "//envs:registry",
        "@com_google_googletest//:gtest_main",
        "@mujoco",
    ],
)

cc_library(
    name = "reacher",
    srcs = ["reacher.cc"],
    hdrs = ["reacher.h"],
    data = ["reacher.xml"],
    alwayslink = 1,
    deps = [
        ":model",
        ":mujoco_env",
        ":tolerance",
        "//base:check",
        "//base:rng",
        "//base:status_macros",
        "//envs:env",
        "//envs:registry",
        "//envs/mujoco/internal:mjcf_edit",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
        "@mujoco",
    ],
)

cc_test(
    name = "reacher_test",
    size = "small",
    srcs = ["reacher_test.cc"],
    deps = [
        ":model",
        ":model_ids",
        ":reacher",
        "//base:check",
        "//base:rng",
        "//base:status_matchers",
        "//envs:env",
        "//envs:registry",
        "@com_google_absl//absl/strings",
        "@com_google_googletest//:gtest_main",
        "@mujoco",
    ],
)

cc_library(
    name = "cheetah",
    srcs = ["cheetah.cc"],
    hdrs = ["cheetah.h"],
    data = ["cheetah.xml"],
    alwayslink = 1,
    deps = [
        ":model",
        ":mujoco_env",
        ":tolerance",
        "//base:rng",
        "//base:status_macros",
        "//envs:env",
        "//envs:registry",
        "//envs/mujoco/internal:mjcf_edit",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
        "@mujoco",
    ],
)

cc_test(
    name = "cheetah_test",
    size = "small",
    srcs = ["cheetah_test.cc"],
    deps = [
        ":cheetah",
        ":model",
        ":model_ids",
        "//base:check",
        "//base:rng",
        "//base:status_matchers",
        "//envs:env",
        "//envs:registry",
        "@com_google_absl//absl/strings",
        "@com_google_googletest//:gtest_main",
        "@mujoco",
    ],
)

# Gymnasium's planar runners: hopper and walker2d share their dynamics, contexts, observation
# and reward (planar_runner.h) and differ in their MJCF and healthy test.
cc_library(
    name = "planar_runner",
    srcs = ["planar_runner.cc"],
    hdrs = ["planar_runner.h"],
    deps = [
        ":model",
        ":mujoco_env",
        "//base:check",
        "//base:rng",
        "//base:status_macros",
        "//envs:env",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
        "@mujoco",
    ],
)

# Test helpers: a runner from its runfile, a state held in the air.
cc_library(
    name = "planar_runner_testing",
    testonly = True,
    hdrs = ["planar_runner_testing.h"],
    deps = [
        ":planar_runner",
        "//base:check",
        "@com_google_absl//absl/status:statusor",
        "@mujoco",
    ],
)

# What the two runners share, tested on both.
cc_test(
    name = "planar_runner_test",
    size = "small",
    srcs = ["planar_runner_test.cc"],
    deps = [
        ":hopper",
        ":model",
        ":planar_runner",
        ":planar_runner_testing",
        ":walker2d",
        "//base:check",
        "//base:rng",
        "//base:status_matchers",
        "//envs:env",
        "//envs:registry",
        "@com_google_absl//absl/strings",
        "@com_google_googletest//:gtest_main",
        "@mujoco",
    ],
)

cc_library(
    name = "walker2d",
    srcs = ["walker2d.cc"],
    hdrs = ["walker2d.h"],
    data = ["walker2d.xml"],
    alwayslink = 1,
    deps = [
        ":planar_runner",
        "//envs:env",
        "//envs:registry",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "walker2d_test",
    size = "small",
    srcs = ["walker2d_test.cc"],
    deps = [
        ":model",
        ":model_ids",
        ":planar_runner",
        ":planar_runner_testing",
        ":walker2d",
        "@com_google_googletest//:gtest_main",
        "@mujoco",
    ],
)

cc_library(
    name = "hopper",
    srcs = ["hopper.cc"],
    hdrs = ["hopper.h"],
    data = ["hopper.xml"],
    alwayslink = 1,
    deps = [
        ":planar_runner",
        "//base:check",
        "//envs:env",
        "//envs:registry",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "hopper_test",
    size = "small",
    srcs = ["hopper_test.cc"],
    deps = [
        ":hopper",
        ":model",
        ":model_ids",
        ":planar_runner",
        ":planar_runner_testing",
        "//base:status_matchers",
        "//envs:env",
        "@com_google_googletest//:gtest_main",
        "@mujoco",
    ],
)

cc_library(
    name = "all_envs",
    deps = [
        ":ball_in_cup",
        ":cartpole",
        ":cheetah",
        ":hopper",
        ":reacher",
        ":walker",
        ":walker2d",
    ],
)

cc_binary(
    name = "mujoco_env_benchmark",
    testonly = True,
    srcs = ["mujoco_env_benchmark.cc"],
    tags = ["benchmark"],
    deps = [
        ":ball_in_cup",
        ":cartpole",
        ":cheetah",
        ":hopper",
        ":model",
        ":mujoco_env",
        ":planar_runner",
        ":reacher",
        ":walker",
        ":walker2d",
        "//base:rng",
        "//envs:env",
        "@com_github_google_benchmark//:benchmark_main",
        "@com_google_absl//absl/status:statusor",
        "@mujoco",
    ],
)

# Test helper: the id of a named element of a compiled model.
cc_library(
    name = "model_ids",
    testonly = True,
    hdrs = ["model_ids.h"],
    deps = [
        "//base:check",
        "@mujoco",
    ],
)
