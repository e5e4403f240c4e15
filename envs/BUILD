# Contextual environments (docs/environments.md). Depends on nothing of ctxrl but base/.
#
# Env libraries register themselves by name (registry.h) and are `alwayslink = 1`: link one
# into a binary and MakeEnv / RegisteredNames see its envs.
load("//base:fuzzing.bzl", "ctxrl_fuzz_test")

package(default_visibility = ["//:__subpackages__"])

cc_library(
    name = "env",
    srcs = ["env.cc"],
    hdrs = ["env.h"],
    deps = [
        "//base:check",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "env_test",
    size = "small",
    srcs = ["env_test.cc"],
    deps = [
        ":env",
        "//base:status_matchers",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "registry",
    srcs = ["registry.cc"],
    hdrs = ["registry.h"],
    deps = [
        ":env",
        "//base:check",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/synchronization",
    ],
)

cc_test(
    name = "registry_test",
    size = "small",
    srcs = ["registry_test.cc"],
    deps = [
        ":env",
        ":fake_env",
        ":registry",
        "//base:status_matchers",
        "@com_google_googletest//:gtest_main",
    ],
)

# A configurable test double (acme's fakes); deliberately not registered.
cc_library(
    name = "fake_env",
    testonly = True,
    srcs = ["fake_env.cc"],
    hdrs = ["fake_env.h"],
    deps = [
        ":env",
        "//base:check",
        "//base:rng",
        "//base:status_macros",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
    ],
)

cc_library(
    name = "episode_clock",
    hdrs = ["episode_clock.h"],
    deps = [
        ":env",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
    ],
)

cc_library(
    name = "double_integrator",
    srcs = ["double_integrator.cc"],
    hdrs = ["double_integrator.h"],
    alwayslink = 1,
    deps = [
        ":env",
        ":episode_clock",
        ":registry",
        "//base:check",
        "//base:rng",
        "//base:status_macros",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "double_integrator_test",
    size = "small",
    srcs = ["double_integrator_test.cc"],
    deps = [
        ":double_integrator",
        ":env",
        "//base:status_matchers",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_binary(
    name = "double_integrator_benchmark",
    testonly = True,
    srcs = ["double_integrator_benchmark.cc"],
    tags = ["benchmark"],
    deps = [
        ":double_integrator",
        ":env",
        "@com_github_google_benchmark//:benchmark_main",
    ],
)

cc_library(
    name = "ode",
    srcs = ["ode.cc"],
    hdrs = ["ode.h"],
    alwayslink = 1,
    deps = [
        ":env",
        ":episode_clock",
        ":registry",
        "//base:check",
        "//base:rng",
        "//base:status_macros",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "ode_test",
    size = "small",
    srcs = ["ode_test.cc"],
    deps = [
        ":env",
        ":ode",
        "//base:status_matchers",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_binary(
    name = "ode_benchmark",
    testonly = True,
    srcs = ["ode_benchmark.cc"],
    tags = ["benchmark"],
    deps = [
        ":env",
        ":ode",
        "@com_github_google_benchmark//:benchmark_main",
    ],
)

# The envs of this package (di, di_friction, ode), without MuJoCo.
cc_library(
    name = "builtin_envs",
    deps = [
        ":double_integrator",
        ":ode",
    ],
)

# All six envs of the paper: link this into a binary and MakeEnv knows them all.
cc_library(
    name = "all_envs",
    deps = [
        ":builtin_envs",
        "//envs/mujoco:all_envs",
    ],
)

cc_library(
    name = "context_sets",
    srcs = ["context_sets.cc"],
    hdrs = ["context_sets.h"],
    # numpy-exact linspace: no fused multiply-add in i * step + start
    copts = ["-ffp-contract=off"],
    deps = [
        ":env",
        "//base:check",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "context_sets_test",
    size = "small",
    srcs = ["context_sets_test.cc"],
    deps = [
        ":context_sets",
        ":env",
        "//base:status_matchers",
        "@com_google_googletest//:gtest_main",
    ],
)

# The contract test over every registered env (RegisteredNames()); each env library in deps
# joins it.
cc_test(
    name = "env_contract_test",
    size = "medium",
    srcs = ["env_contract_test.cc"],
    deps = [
        ":all_envs",  # di, di_friction, ode, and envs/mujoco's cartpole, ball_in_cup, walker
        ":context_sets",
        ":env",
        ":registry",
        "//base:rng",
        "//base:status_matchers",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "vector_env",
    srcs = ["vector_env.cc"],
    hdrs = ["vector_env.h"],
    deps = [
        ":context_sets",
        ":env",
        ":registry",
        "//base:check",
        "//base:rng",
        "//base:status_macros",
        "//envs/internal:thread_pool",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "vector_env_test",
    size = "small",
    srcs = ["vector_env_test.cc"],
    deps = [
        ":all_envs",
        ":context_sets",
        ":env",
        ":fake_env",
        ":registry",
        ":vector_env",
        "//base:rng",
        "//base:status_matchers",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_binary(
    name = "vector_env_benchmark",
    testonly = True,
    srcs = ["vector_env_benchmark.cc"],
    tags = ["benchmark"],
    deps = [
        ":all_envs",
        ":context_sets",
        ":vector_env",
        "//base:rng",
        "@com_github_google_benchmark//:benchmark_main",
    ],
)

# bazel run //envs:rollout -- --env=di --context=mass=0.5,action_factor=-1 --episodes=3
cc_binary(
    name = "rollout",
    srcs = ["rollout_main.cc"],
    deps = [
        ":all_envs",
        ":env",
        ":registry",
        "//base:command_line",
        "//base:rng",
        "//base:status_macros",
        "@com_google_absl//absl/flags:flag",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings:str_format",
    ],
)

# bazel run //envs:print_context_sets -- --env=di   (the library already owns :context_sets)
cc_binary(
    name = "print_context_sets",
    srcs = ["print_context_sets_main.cc"],
    deps = [
        ":context_sets",
        ":env",
        "//base:command_line",
        "//base:status_macros",
        "@com_google_absl//absl/flags:flag",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
    ],
)

# The CLIs' context strings: parse, print back, validate (base/fuzzing.bzl)
ctxrl_fuzz_test(
    name = "context_string_fuzz_test",
    srcs = ["context_string_fuzz_test.cc"],
    corpus = "fuzz/context_string",
    deps = [
        ":builtin_envs",
        ":env",
        ":registry",
        "//base:check",
    ],
)
