# Evaluation (docs/architecture.md): zero-shot statistics, context-representation analysis,
# the `aggregate` report tool (the results format is //results).
load("//base:fuzzing.bzl", "ctxrl_fuzz_test")
load("//eval:copts.bzl", "EIGEN_COPTS")

package(default_visibility = ["//:__subpackages__"])


cc_library(
    name = "statistics",
    srcs = ["statistics.cc"],
    hdrs = ["statistics.h"],
    copts = EIGEN_COPTS,
    deps = [
        "//base:check",
        "//base:rng",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
        "@eigen",
    ],
)

cc_test(
    name = "statistics_test",
    size = "small",
    srcs = ["statistics_test.cc"],
    copts = EIGEN_COPTS,
    deps = [
        ":statistics",
        "//base:rng",
        "//base:status_matchers",
        "@com_google_absl//absl/status",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_binary(
    name = "statistics_benchmark",
    testonly = True,
    srcs = ["statistics_benchmark.cc"],
    copts = EIGEN_COPTS,
    tags = ["benchmark"],
    deps = [
        ":statistics",
        "//base:rng",
        "@com_github_google_benchmark//:benchmark_main",
    ],
)

cc_library(
    name = "representation",
    srcs = ["representation.cc"],
    hdrs = ["representation.h"],
    # -fopenmp-simd: honour `#pragma omp simd` (vectorised float reductions in the t-SNE
    # loops) without the OpenMP runtime.
    copts = ["-fopenmp-simd"] + EIGEN_COPTS,
    linkopts = ["-pthread"],
    deps = [
        "//base:check",
        "//base:rng",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
        "@eigen",
    ],
)

cc_test(
    name = "representation_test",
    size = "small",
    srcs = ["representation_test.cc"],
    copts = EIGEN_COPTS,
    deps = [
        ":representation",
        "//base:rng",
        "//base:status_matchers",
        "@com_google_absl//absl/status",
        "@com_google_googletest//:gtest_main",
        "@eigen",
    ],
)

cc_binary(
    name = "representation_benchmark",
    testonly = True,
    srcs = ["representation_benchmark.cc"],
    copts = EIGEN_COPTS,
    tags = ["benchmark"],
    deps = [
        ":representation",
        "//base:rng",
        "@com_github_google_benchmark//:benchmark_main",
        "@eigen",
    ],
)

cc_library(
    name = "report",
    srcs = ["report.cc"],
    hdrs = ["report.h"],
    copts = EIGEN_COPTS,
    deps = [
        ":method_order",
        ":report_config",
        ":report_diagnostics",
        ":report_files",
        ":report_grid",
        ":report_heatmap",
        ":report_profiles",
        ":report_rows",
        ":representation",
        ":statistics",
        "//base:rng",
        "//base:status_macros",
        "//results:results_cc_proto",
        "//results:scoring",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
        "@eigen",
    ],
)

# The order of methods in every table (the paper's Table 2 order, then the rest).
cc_library(
    name = "method_order",
    srcs = ["method_order.cc"],
    hdrs = ["method_order.h"],
    deps = ["@com_google_absl//absl/strings"],
)

cc_test(
    name = "method_order_test",
    size = "small",
    srcs = ["method_order_test.cc"],
    deps = [
        ":method_order",
        "@com_google_googletest//:gtest_main",
    ],
)

# The report's pieces (eval/report.h composes them): cell formatting, tables as CSV and
# Markdown, what produced the runs, per-context returns, performance profiles, training
# diagnostics, index.md.
cc_library(
    name = "report_csv",
    srcs = ["report_csv.cc"],
    hdrs = ["report_csv.h"],
    deps = [
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/strings:str_format",
    ],
)

cc_library(
    name = "report_table",
    srcs = ["report_table.cc"],
    hdrs = ["report_table.h"],
    deps = [
        ":report_csv",
        "//base:check",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "report_table_test",
    size = "small",
    srcs = ["report_table_test.cc"],
    deps = [
        ":report_table",
        "@com_google_googletest//:gtest_main",
    ],
)

# What BuildReport computes (header only).
cc_library(
    name = "report_rows",
    hdrs = ["report_rows.h"],
    copts = EIGEN_COPTS,
    deps = [
        ":report_config",
        ":report_diagnostics",
        ":report_heatmap",
        ":report_profiles",
        ":statistics",
    ],
)

cc_library(
    name = "report_grid",
    srcs = ["report_grid.cc"],
    hdrs = ["report_grid.h"],
    copts = EIGEN_COPTS,
    deps = [
        ":method_order",
        ":statistics",
        "//base:status_macros",
        "//results:results_cc_proto",
        "//results:scoring",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "report_grid_test",
    size = "small",
    srcs = ["report_grid_test.cc"],
    deps = [
        ":report_grid",
        "//base:status_matchers",
        "//results:results_cc_proto",
        "@com_google_absl//absl/status",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "report_files",
    srcs = ["report_files.cc"],
    hdrs = ["report_files.h"],
    copts = EIGEN_COPTS,
    deps = [
        ":report_config",
        ":report_csv",
        ":report_diagnostics",
        ":report_heatmap",
        ":report_index",
        ":report_profiles",
        ":report_rows",
        ":report_table",
        ":statistics",
        "//base:file_io",
        "//base:status_macros",
        "//results:results_cc_proto",
        "//results:scoring",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/strings:str_format",
    ],
)

cc_library(
    name = "report_config",
    srcs = ["report_config.cc"],
    hdrs = ["report_config.h"],
    deps = [
        ":report_table",
        "//base:text_proto",
        "//contextual:run_config_cc_proto",
        "//results:results_cc_proto",
        "//contextual:run_config",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
        "@com_google_protobuf//:protobuf",
    ],
)

cc_library(
    name = "report_heatmap",
    srcs = ["report_heatmap.cc"],
    hdrs = ["report_heatmap.h"],
    deps = [
        ":report_csv",
        ":report_table",
        "//base:check",
        "//results:results_cc_proto",
        "//results:scoring",
        "@com_google_absl//absl/strings",
    ],
)

cc_library(
    name = "report_profiles",
    srcs = ["report_profiles.cc"],
    hdrs = ["report_profiles.h"],
    copts = EIGEN_COPTS,
    deps = [
        ":report_csv",
        ":report_table",
        ":statistics",
        "//base:check",
        "@com_google_absl//absl/strings",
        "@eigen",
    ],
)

cc_library(
    name = "report_diagnostics",
    srcs = ["report_diagnostics.cc"],
    hdrs = ["report_diagnostics.h"],
    deps = [
        ":report_csv",
        ":report_table",
        "//results:results_cc_proto",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_library(
    name = "report_index",
    srcs = ["report_index.cc"],
    hdrs = ["report_index.h"],
    deps = [
        ":report_config",
        "//base:check",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "report_test",
    size = "small",
    srcs = ["report_test.cc"],
    copts = EIGEN_COPTS,
    deps = [
        ":report",
        ":results_dirs",
        ":synthetic_results",
        "//base:file_io",
        "//base:status_matchers",
        "//results:results_cc_proto",
        "//results:results_io",
        "//results:scoring",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/strings:str_format",
        "@com_google_googletest//:gtest_main",
    ],
)

# Several results directories read as one (//eval:aggregate --results=DIR1,DIR2).
cc_library(
    name = "results_dirs",
    srcs = ["results_dirs.cc"],
    hdrs = ["results_dirs.h"],
    deps = [
        "//base:check",
        "//base:status_macros",
        "//results:results_cc_proto",
        "//results:results_io",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_library(
    name = "synthetic_results",
    testonly = True,
    srcs = ["synthetic_results.cc"],
    hdrs = ["synthetic_results.h"],
    deps = [
        ":statistics",
        "//base:check",
        "//base:rng",
        "//base:status_macros",
        "//results:results_cc_proto",
        "//results:results_io",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
    ],
)

cc_binary(
    name = "make_synthetic_results",
    testonly = True,
    srcs = ["make_synthetic_results.cc"],
    deps = [
        ":synthetic_results",
        "//base:command_line",
        "//base:status_macros",
        "//results:results_cc_proto",
        "//results:results_io",
        "@com_google_absl//absl/flags:flag",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
    ],
)

# Figures are drawn by plot_results.py run with /usr/bin/python3 from the aggregate binary,
# not a py_binary: Bazel 4.2's autodetected Python toolchain runs the first python3 on PATH
# (here a pyenv interpreter without matplotlib); see aggregate.cc.
exports_files(["plot_results.py"] + glob(["sweeps/*.pbtxt"]))

cc_library(
    name = "figures",
    srcs = ["figures.cc"],
    hdrs = ["figures.h"],
    data = ["plot_results.py"],
    deps = [
        "@bazel_tools//tools/cpp/runfiles",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
    ],
)

cc_binary(
    name = "aggregate",
    srcs = ["aggregate.cc"],
    deps = [
        ":figures",
        ":report",
        ":results_dirs",
        ":sweep",
        "//base:command_line",
        "//base:file_io",
        "//base:status_macros",
        "//results:results_io",
        "@com_google_absl//absl/flags:flag",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
    ],
)

sh_test(
    name = "aggregate_test",
    size = "medium",
    srcs = ["aggregate_test.sh"],
    args = [
        "$(location :make_synthetic_results)",
        "$(location :aggregate)",
    ],
    data = [
        ":aggregate",
        ":make_synthetic_results",
    ],
)

# The paper's §5.5 context-representation experiment as one command (docs/experiments.md).
cc_binary(
    name = "representation_experiment",
    srcs = ["representation_experiment_main.cc"],
    deps = [
        ":figures",
        ":report",
        "//base:command_line",
        "//base:file_io",
        "//base:status_macros",
        "//base:text_proto",
        "//contextual:run_config_cc_proto",
        "//contextual:registry",
        "//envs/mujoco:all_envs",
        "//envs:env",
        "//results:results_io",
        "//rl:trainer",
        "@com_google_absl//absl/flags:flag",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/strings:str_format",
    ],
)

proto_library(
    name = "sweep_proto",
    srcs = ["sweep.proto"],
    deps = ["//contextual:run_config_proto"],
)

proto_library(
    name = "legacy_sweep_proto",
    srcs = ["legacy_sweep.proto"],
    deps = ["//contextual:legacy_run_config_proto"],
)

cc_proto_library(
    name = "legacy_sweep_cc_proto",
    deps = [":legacy_sweep_proto"],
)

cc_proto_library(
    name = "sweep_cc_proto",
    deps = [":sweep_proto"],
)

cc_library(
    name = "sweep",
    srcs = ["sweep.cc"],
    hdrs = ["sweep.h"],
    deps = [
        ":sweep_cc_proto",
        "//base:status_macros",
        "//base:text_proto",
        ":legacy_sweep_cc_proto",
        "//contextual:legacy_run_config",
        "//contextual:registry",
        "//contextual:run_config",
        "//contextual:run_config_cc_proto",
        "//envs:context_sets",
        "//results:results_cc_proto",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "sweep_test",
    size = "small",
    srcs = ["sweep_test.cc"],
    data = glob(["sweeps/*.pbtxt"]),
    deps = [
        ":sweep",
        "//base:file_io",
        "//base:status_matchers",
        "//base:text_proto",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "run_launcher",
    srcs = ["run_launcher.cc"],
    hdrs = ["run_launcher.h"],
    deps = [
        ":sweep",
        "//base:text_proto",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_library(
    name = "slurm_backend",
    srcs = ["slurm_backend.cc"],
    hdrs = ["slurm_backend.h"],
    deps = [
        ":run_launcher",
        ":sweep",
        "//base:check",
        "//base:checksummed_file",
        "//base:file_io",
        "//base:status_macros",
        "//envs:context_sets",
        "//results:results_io",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/strings:str_format",
    ],
)

cc_test(
    name = "slurm_backend_test",
    size = "small",
    srcs = ["slurm_backend_test.cc"],
    deps = [
        ":slurm_backend",
        ":sweep",
        "//base:file_io",
        "//base:status_matchers",
        "@com_google_absl//absl/strings",
        "@com_google_googletest//:gtest_main",
    ],
)

# An experiment grid as one command (docs/experiments.md, "sweeps").
cc_binary(
    name = "experiment",
    srcs = ["experiment_main.cc"],
    data = [
        "//contextual:train",
    ] + glob(["sweeps/*.pbtxt"]),
    deps = [
        ":figures",
        ":report",
        ":run_launcher",
        ":slurm_backend",
        ":sweep",
        "//base:command_line",
        "//base:file_io",
        "//base:file_lock",
        "//base:progress",
        "//base:status_macros",
        "//base:text_proto",
        "//results:results_io",
        "//contextual:run_config",
        "@bazel_tools//tools/cpp/runfiles",
        "@com_google_absl//absl/flags:flag",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/strings:str_format",
    ],
)

sh_test(
    name = "experiment_test",
    size = "large",  # 12 runs, five times killed: 25 s alone, 187 s beside CI's other tests
    srcs = ["experiment_test.sh"],
    args = [
        "$(location :experiment)",
        "$(location :aggregate)",
    ],
    data = [
        ":aggregate",
        ":experiment",
        "//results:results.proto",
    ],
    tags = ["no_sanitizers"],  # trains a grid of runs: ~10x slower under ASan
)

# The sweep spec of //eval:experiment: parse and plan (base/fuzzing.bzl)
ctxrl_fuzz_test(
    name = "sweep_fuzz_test",
    srcs = ["sweep_fuzz_test.cc"],
    corpus = "fuzz/sweep",
    deps = [
        ":sweep",
        "//base:check",
        "//contextual:registry",
    ],
)

# Result files as //eval:aggregate reads them: parse, then report (base/fuzzing.bzl)
ctxrl_fuzz_test(
    name = "run_result_fuzz_test",
    srcs = ["run_result_fuzz_test.cc"],
    corpus = "fuzz/run_result",
    deps = [
        ":report",
        "//base:check",
        "//base:file_io",
        "//results:results_io",
    ],
)
