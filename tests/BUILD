# Cross-package and learning tests. Learning tests are size = "large", with fixed seeds and a
# bounded step budget.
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
        ":di_learning",
        "//base:status_matchers",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "di_learning",
    testonly = True,
    srcs = ["di_learning.cc"],
    hdrs = ["di_learning.h"],
    deps = [
        "//base:status_macros",
        "//base:text_proto",
        "//contextual:run_config_cc_proto",
        "//contextual:registry",
        "//envs:builtin_envs",
        "//results:results_cc_proto",
        "//results:scoring",
        "//rl:trainer",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/strings:str_format",
    ],
)

cc_test(
    name = "concat_learns_di_test",
    size = "large",
    srcs = ["concat_learns_di_test.cc"],
    deps = [
        ":di_learning",
        "//base:status_matchers",
        "//results:results_cc_proto",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_test(
    name = "da_learns_di_test",
    size = "large",
    # two or three seeds of ~4 min each on a loaded 2.6 GHz Xeon
    srcs = ["da_learns_di_test.cc"],
    deps = [
        ":di_learning",
        "//base:status_matchers",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_test(
    name = "dma_star_learns_di_test",
    size = "large",
    srcs = ["dma_star_learns_di_test.cc"],
    deps = [
        ":di_learning",
        "//base:status_matchers",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_test(
    name = "dma_star_sh_learns_di_test",
    size = "large",
    timeout = "eternal",  # one run of ~16 minutes on a loaded 2.6 GHz Xeon
    srcs = ["dma_star_sh_learns_di_test.cc"],
    deps = [
        ":di_learning",
        "//base:status_matchers",
        "//results:results_cc_proto",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_test(
    name = "diagnostics_show_learning_test",
    size = "medium",
    srcs = ["diagnostics_show_learning_test.cc"],
    tags = ["no_sanitizers"],  # trains a short run
    deps = [
        ":di_learning",
        "//base:file_io",
        "//base:status_matchers",
        "@com_google_absl//absl/strings",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_test(
    name = "dr_cannot_solve_di_test",
    size = "large",
    srcs = ["dr_cannot_solve_di_test.cc"],
    deps = [
        ":di_learning",
        "//base:status_matchers",
        "//results:results_cc_proto",
        "@com_google_googletest//:gtest_main",
    ],
)

sh_test(
    name = "bad_input_test",
    size = "small",
    srcs = ["bad_input_test.sh"],
    args = [
        "$(location //rl:train)",
        "$(location //envs:rollout)",
        "$(location //envs:print_context_sets)",
        "$(location //eval:aggregate)",
        "$(location //eval:experiment)",
    ],
    data = [
        "//envs:print_context_sets",
        "//envs:rollout",
        "//eval:aggregate",
        "//eval:experiment",
        "//rl:train",
    ],
)

# --help of every user-facing binary, and an unknown flag of those bad_input_test leaves out.
sh_test(
    name = "help_test",
    size = "small",
    srcs = ["help_test.sh"],
    args = [
        "$(location //rl:train) steps",
        "$(location //envs:rollout) episodes",
        "$(location //envs:print_context_sets) set",
        "$(location //eval:aggregate) results",
        "$(location //eval:experiment) sweep",
        "$(location //eval:representation_experiment) lengths",
        "$(location //eval:make_synthetic_results) seeds",
        "$(location //nn:mlp_demo) steps",
        "$(location //eval/reproduction:add_run) ledger",
        "$(location //eval/reproduction:report) check",
        "$(location //eval/oracle:oracle_aer) envs",
        "$(location //results:show) proto",
    ],
    data = [
        "//envs:print_context_sets",
        "//envs:rollout",
        "//eval:aggregate",
        "//eval:experiment",
        "//eval:make_synthetic_results",
        "//eval:representation_experiment",
        "//eval/oracle:oracle_aer",
        "//eval/reproduction:add_run",
        "//eval/reproduction:report",
        "//nn:mlp_demo",
        "//results:show",
        "//rl:train",
    ],
)

# The first line of a run says what it will do (contextual/train_main.cc); a bare train too.
sh_test(
    name = "run_banner_test",
    size = "small",
    srcs = ["run_banner_test.sh"],
    args = ["$(location //rl:train)"],
    data = ["//rl:train"],
)

# //results:show on a run written here and on a truncated copy.
sh_test(
    name = "show_test",
    size = "small",
    srcs = ["show_test.sh"],
    args = [
        "$(location //results:show)",
        "$(location //eval:make_synthetic_results)",
    ],
    data = [
        "//eval:make_synthetic_results",
        "//results:results.proto",
        "//results:show",
    ],
)

cc_test(
    name = "amago_learns_di_test",
    size = "large",
    timeout = "eternal",  # 50 000 updates: ~4.5 min on an AMD EPYC, ~19 on a loaded Xeon
    srcs = ["amago_learns_di_test.cc"],
    deps = [
        ":di_learning",
        "//base:status_matchers",
        "//base:text_proto",
        "//contextual:run_config_cc_proto",
        "//contextual:registry",
        "//envs:builtin_envs",
        "//results:results_cc_proto",
        "//rl:agent",
        "//rl:trainer",
        "@com_google_googletest//:gtest_main",
    ],
)

# Trains short DMA* and DMA*-SH runs while Eigen is told the caches of different CPUs; the
# RunResults must be identical (docs/architecture.md, "Numerics").
cc_test(
    name = "same_numbers_whatever_caches_test",
    size = "medium",
    srcs = ["same_numbers_whatever_caches_test.cc"],
    tags = ["no_sanitizers"],  # whole training runs: ~10x slower under ASan
    deps = [
        ":di_learning",
        "//base:file_io",
        "//base:status_matchers",
        "//results:results_cc_proto",
        "@com_google_googletest//:gtest_main",
        "@eigen",
    ],
)

# The same short DMA*-SH run on one and on two GEMM threads: identical RunResults. Alone on the
# machine (exclusive): a spinning GEMM helper beside another test waits for its core.
cc_test(
    name = "same_numbers_whatever_threads_test",
    size = "medium",
    srcs = ["same_numbers_whatever_threads_test.cc"],
    tags = [
        "exclusive",
        "no_sanitizers",  # whole training runs: ~10x slower under ASan
    ],
    deps = [
        ":di_learning",
        "//base:file_io",
        "//base:status_matchers",
        "//results:results_cc_proto",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_test(
    name = "every_method_resumes_test",
    size = "medium",
    # 182 s on a loaded EPYC, 118 s of it the paper-sized Amago: room for a 2.4x slower machine
    timeout = "long",
    srcs = ["every_method_resumes_test.cc"],
    tags = ["no_sanitizers"],  # whole training runs: ~10x slower under ASan
    deps = [
        "//base:file_io",
        "//base:status_macros",
        "//base:status_matchers",
        "//base:text_proto",
        "//contextual:registry",
        "//envs:builtin_envs",
        "//results:results_cc_proto",
        "//rl:trainer",
        "@com_google_absl//absl/status:statusor",
        "@com_google_googletest//:gtest_main",
    ],
)

# Needs root, slurm-wlm and munge (setup.sh installs them); brings up its own single-node Slurm.
sh_test(
    name = "slurm_sweep_test",
    size = "large",
    srcs = ["slurm_sweep_test.sh"],
    args = [
        "$(location //eval:experiment)",
        "$(location //eval:aggregate)",
        "$(location //eval:sweeps/smoke.pbtxt)",
        "$(location slurm/local_cluster.sh)",
    ],
    data = [
        "slurm/local_cluster.sh",
        "//eval:aggregate",
        "//eval:experiment",
        "//eval:sweeps/smoke.pbtxt",
        "//results:results.proto",
    ],
    tags = [
        "no_sanitizers",  # trains a grid of runs
        "no-sandbox",  # the daemons need the real /tmp and network
    ],
)

cc_library(
    name = "mujoco_learning",
    testonly = True,
    srcs = ["mujoco_learning.cc"],
    hdrs = ["mujoco_learning.h"],
    deps = [
        "//base:rng",
        "//base:status_macros",
        "//base:text_proto",
        "//contextual:registry",
        "//contextual:run_config_cc_proto",
        "//envs:context_sets",
        "//envs:env",
        "//envs:registry",
        "//envs/mujoco:all_envs",
        "//results:results_cc_proto",
        "//results:scoring",
        "//rl:trainer",
        "@com_google_absl//absl/status:statusor",
    ],
)

cc_test(
    name = "dr_learns_later_envs_test",
    size = "large",
    srcs = ["dr_learns_later_envs_test.cc"],
    deps = [
        ":mujoco_learning",
        "//base:status_matchers",
        "//envs:env",
        "//results:results_cc_proto",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_test(
    name = "concat_beats_dr_on_reacher_test",
    size = "large",
    srcs = ["concat_beats_dr_on_reacher_test.cc"],
    deps = [
        ":mujoco_learning",
        "//base:status_matchers",
        "//results:results_cc_proto",
        "@com_google_googletest//:gtest_main",
    ],
)
