# Neural-network building blocks: parameters, initialisation, layers, optimizers.
# Targets marked public are the API other workspaces depend on (docs/autodiff.md).

load("//base:fuzzing.bzl", "ctxrl_fuzz_test")

package(default_visibility = ["//:__subpackages__"])

cc_library(
    name = "parameter_set",
    srcs = ["parameter_set.cc"],
    hdrs = ["parameter_set.h"],
    visibility = ["//visibility:public"],
    deps = [
        "//autodiff:var",
        "//base:check",
        "//tensor",
    ],
)

cc_library(
    name = "init",
    srcs = ["init.cc"],
    hdrs = ["init.h"],
    visibility = ["//visibility:public"],
    deps = [
        "//base:check",
        "//base:rng",
        "//tensor",
        "//tensor:random",
    ],
)

cc_library(
    name = "adam",
    srcs = ["adam.cc"],
    hdrs = ["adam.h"],
    visibility = ["//visibility:public"],
    deps = [
        "//autodiff:var",
        "//base:check",
        "//tensor",
        "//tensor:exact_math",
    ],
)

cc_library(
    name = "loss_step",
    srcs = ["loss_step.cc"],
    hdrs = ["loss_step.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":adam",
        "//autodiff:compiled_graph",
        "//autodiff:var",
        "//base:check",
        "//tensor",
    ],
)

cc_library(
    name = "named_step",
    hdrs = ["named_step.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":adam",
        ":loss_step",
        "//autodiff:var",
        "//tensor",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "named_step_test",
    size = "small",
    srcs = ["named_step_test.cc"],
    deps = [
        ":adam",
        ":named_step",
        "//autodiff/ops",
        "//autodiff:var",
        "//base:rng",
        "//tensor",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "term_steps",
    hdrs = ["term_steps.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":adam",
        ":named_step",
        "//autodiff:var",
        "//base:check",
        "//tensor",
        "//tensor:gemm",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "term_steps_test",
    size = "small",
    srcs = ["term_steps_test.cc"],
    deps = [
        ":adam",
        ":linear",
        ":term_steps",
        "//autodiff/ops",
        "//autodiff:var",
        "//base:rng",
        "//tensor",
        "//tensor:gemm",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "numerics_fingerprint",
    srcs = ["numerics_fingerprint.cc"],
    hdrs = ["numerics_fingerprint.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":adam",
        ":loss_step",
        ":mlp",
        "//autodiff/ops",
        "//autodiff:var",
        "//base:file_io",
        "//base:rng",
        "//tensor",
        "//tensor:random",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
    ],
)

# ctxrl's fingerprint per instruction set, for this test and a consumer workspace's
exports_files(["testdata/numerics_fingerprint.txt"])

cc_test(
    name = "numerics_fingerprint_test",
    size = "small",
    srcs = ["numerics_fingerprint_test.cc"],
    data = ["testdata/numerics_fingerprint.txt"],
    deps = [
        ":numerics_fingerprint",
        "//base:status_matchers",
        "@com_google_absl//absl/status",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_test(
    name = "loss_step_test",
    size = "small",
    srcs = ["loss_step_test.cc"],
    deps = [
        ":adam",
        ":loss_step",
        ":mlp",
        "//autodiff/ops",
        "//base:rng",
        "//tensor",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_test(
    name = "adam_test",
    size = "small",
    srcs = ["adam_test.cc"],
    deps = [
        ":adam",
        ":init",
        "//autodiff/ops",
        "//base:rng",
        "//tensor:exact_math",
        "//tensor:gemm",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

# The README's first demo: an MLP regression trained with Adam, printing its learning curve.
cc_binary(
    name = "mlp_demo",
    srcs = ["mlp_demo.cc"],
    deps = [
        ":adam",
        ":init",
        "//autodiff/ops",
        "//base:command_line",
        "//base:rng",
        "//tensor:random",
        "@com_google_absl//absl/flags:flag",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
    ],
)

cc_library(
    name = "linear",
    srcs = ["linear.cc"],
    hdrs = ["linear.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":init",
        ":parameter_set",
        "//autodiff:var",
        "//autodiff/ops:arithmetic",
        "//autodiff/ops:matmul",
        "//autodiff/ops:shape",
        "//base:check",
        "//base:rng",
        "//tensor",
    ],
)

cc_test(
    name = "linear_test",
    size = "small",
    srcs = ["linear_test.cc"],
    deps = [
        ":linear",
        "//autodiff:gradient_check",
        "//autodiff:var",
        "//autodiff/ops",
        "//base:rng",
        "//tensor",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "mlp",
    srcs = ["mlp.cc"],
    hdrs = ["mlp.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":linear",
        ":parameter_set",
        "//autodiff:var",
        "//autodiff/ops:activation",
        "//base:check",
        "//base:rng",
    ],
)

cc_test(
    name = "mlp_test",
    size = "small",
    srcs = ["mlp_test.cc"],
    deps = [
        ":mlp",
        "//autodiff:gradient_check",
        "//autodiff:var",
        "//base:rng",
        "//tensor",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "polyak",
    srcs = ["polyak.cc"],
    hdrs = ["polyak.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":parameter_set",
        "//base:check",
    ],
)

cc_test(
    name = "polyak_test",
    size = "small",
    srcs = ["polyak_test.cc"],
    deps = [
        ":polyak",
        "//tensor",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "grad_clip",
    srcs = ["grad_clip.cc"],
    hdrs = ["grad_clip.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":parameter_set",
        "//autodiff:var",
        "//base:check",
        "//tensor",
    ],
)

cc_test(
    name = "grad_clip_test",
    size = "small",
    srcs = ["grad_clip_test.cc"],
    deps = [
        ":grad_clip",
        "//autodiff/ops",
        "//tensor",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_binary(
    name = "mlp_step_benchmark",
    testonly = True,
    srcs = ["mlp_step_benchmark.cc"],
    tags = ["benchmark"],
    deps = [
        ":adam",
        ":init",
        "//autodiff:compiled_graph",
        "//autodiff/ops",
        "//base:heap_counter",
        "//base:rng",
        "//tensor:allocator",
        "//tensor:random",
        "@com_github_google_benchmark//:benchmark_main",
    ],
)

cc_library(
    name = "normalization",
    srcs = ["normalization.cc"],
    hdrs = ["normalization.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":parameter_set",
        "//autodiff:var",
        "//autodiff/ops:arithmetic",
        "//autodiff/ops:math",
        "//autodiff/ops:reduce",
        "//autodiff/ops:shape",
        "//autodiff/ops:softmax",
        "//base:check",
        "//tensor",
    ],
)

cc_test(
    name = "normalization_test",
    size = "small",
    srcs = ["normalization_test.cc"],
    deps = [
        ":normalization",
        "//autodiff:gradient_check",
        "//autodiff:var",
        "//base:rng",
        "//tensor",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "dropout",
    srcs = ["dropout.cc"],
    hdrs = ["dropout.h"],
    visibility = ["//visibility:public"],
    deps = [
        "//autodiff:var",
        "//autodiff/ops:arithmetic",
        "//base:check",
        "//base:rng",
        "//tensor",
        "//tensor:random",
    ],
)

cc_test(
    name = "dropout_test",
    size = "small",
    srcs = ["dropout_test.cc"],
    deps = [
        ":dropout",
        "//autodiff:gradient_check",
        "//autodiff:var",
        "//base:rng",
        "//tensor",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "window",
    srcs = ["window.cc"],
    hdrs = ["window.h"],
    visibility = ["//visibility:public"],
    deps = [
        "//autodiff:var",
        "//autodiff/ops:arithmetic",
        "//autodiff/ops:shape",
        "//base:check",
        "//base:rng",
        "//tensor",
    ],
)

cc_test(
    name = "window_test",
    size = "small",
    srcs = ["window_test.cc"],
    deps = [
        ":window",
        "//autodiff:gradient_check",
        "//autodiff:var",
        "//base:rng",
        "//tensor",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "lstm_layer",
    srcs = ["internal/lstm_layer.cc"],
    hdrs = ["internal/lstm_layer.h"],
    visibility = ["//nn:__subpackages__"],
    deps = [
        "//autodiff:var",
        "//base:check",
        "//tensor",
        "//tensor:gemm",
        "@eigen",
    ],
)

cc_library(
    name = "lstm",
    srcs = ["lstm.cc"],
    hdrs = ["lstm.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":init",
        ":linear",
        ":lstm_layer",
        ":parameter_set",
        ":rows_view",
        "//autodiff:var",
        "//autodiff/ops:activation",
        "//autodiff/ops:arithmetic",
        "//autodiff/ops:matmul",
        "//autodiff/ops:shape",
        "//base:check",
        "//base:rng",
    ],
)

cc_test(
    name = "lstm_test",
    size = "small",
    srcs = ["lstm_test.cc"],
    deps = [
        ":lstm",
        ":lstm_layer",
        "//autodiff:gradient_check",
        "//autodiff:var",
        "//autodiff/ops",
        "//autodiff/ops:shape",
        "//base:rng",
        "//tensor",
        "//tensor:gemm",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "gru",
    srcs = ["gru.cc"],
    hdrs = ["gru.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":init",
        ":linear",
        ":lstm",
        ":parameter_set",
        "//autodiff:var",
        "//autodiff/ops:activation",
        "//autodiff/ops:arithmetic",
        "//autodiff/ops:matmul",
        "//autodiff/ops:shape",
        "//base:check",
        "//base:rng",
        "//tensor",
    ],
)

cc_test(
    name = "gru_test",
    size = "small",
    srcs = ["gru_test.cc"],
    deps = [
        ":gru",
        "//autodiff:compiled_graph",
        "//autodiff:gradient_check",
        "//autodiff:var",
        "//autodiff/ops",
        "//autodiff/ops:shape",
        "//base:rng",
        "//tensor",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "rows_view",
    srcs = ["internal/rows_view.cc"],
    hdrs = ["internal/rows_view.h"],
    visibility = ["//nn:__subpackages__"],
    deps = [
        "//autodiff:var",
        "//base:check",
        "//tensor",
    ],
)

cc_library(
    name = "hypernetwork",
    srcs = ["hypernetwork.cc"],
    hdrs = ["hypernetwork.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":linear",
        ":mlp",
        ":parameter_set",
        ":rows_view",
        "//autodiff:var",
        "//autodiff/ops:shape",
        "//base:check",
        "//base:rng",
        "//tensor",
    ],
)

cc_test(
    name = "hypernetwork_test",
    size = "small",
    srcs = ["hypernetwork_test.cc"],
    deps = [
        ":adapter",
        ":hypernetwork",
        "//autodiff:gradient_check",
        "//autodiff:var",
        "//autodiff/ops",
        "//base:rng",
        "//tensor",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "generated_adapter",
    srcs = ["internal/generated_adapter.cc"],
    hdrs = ["internal/generated_adapter.h"],
    visibility = ["//nn:__subpackages__"],
    deps = [
        "//autodiff:var",
        "//base:check",
        "//tensor",
        "//tensor:gemm",
        "@eigen",
    ],
)

cc_library(
    name = "adapter",
    srcs = ["adapter.cc"],
    hdrs = ["adapter.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":generated_adapter",
        ":hypernetwork",
        ":linear",
        ":rows_view",
        "//autodiff:var",
        "//autodiff/ops:activation",
        "//autodiff/ops:arithmetic",
        "//autodiff/ops:matmul",
        "//autodiff/ops:shape",
        "//base:check",
        "//tensor",
    ],
)

cc_test(
    name = "adapter_test",
    size = "small",
    srcs = ["adapter_test.cc"],
    deps = [
        ":adam",
        ":adapter",
        ":generated_adapter",
        ":hypernetwork",
        ":loss_step",
        "//autodiff:gradient_check",
        "//autodiff:var",
        "//autodiff/ops",
        "//base:heap_counter",
        "//base:rng",
        "//tensor",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "adapted_mlp",
    srcs = ["adapted_mlp.cc"],
    hdrs = ["adapted_mlp.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":adapter",
        ":linear",
        ":mlp",
        ":parameter_set",
        "//autodiff:var",
        "//autodiff/ops:activation",
        "//autodiff/ops:shape",
        "//base:check",
        "//base:rng",
    ],
)

cc_test(
    name = "adapted_mlp_test",
    size = "small",
    srcs = ["adapted_mlp_test.cc"],
    deps = [
        ":adapted_mlp",
        ":hypernetwork",
        ":mlp",
        "//autodiff/ops",
        "//base:rng",
        "//tensor",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

proto_library(
    name = "checkpoint_proto",
    srcs = ["checkpoint.proto"],
)

cc_proto_library(
    name = "checkpoint_cc_proto",
    deps = [":checkpoint_proto"],
)

cc_library(
    name = "checkpoint",
    srcs = ["checkpoint.cc"],
    hdrs = ["checkpoint.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":adam",
        ":checkpoint_cc_proto",
        ":parameter_set",
        "//base:check",
        "//base:checksummed_file",
        "//base:file_io",
        "//base:rng",
        "//base:status_macros",
        "//tensor",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "checkpoint_test",
    size = "small",
    srcs = ["checkpoint_test.cc"],
    deps = [
        ":adam",
        ":checkpoint",
        ":mlp",
        "//autodiff:var",
        "//autodiff/ops",
        "//base:file_io",
        "//base:rng",
        "//base:status_matchers",
        "//tensor",
        "//tensor:random",
        "@com_google_absl//absl/status",
        "@com_google_googletest//:gtest_main",
    ],
)

# Learning test: the LSTM infers a hidden slope from a shuffled set of (x, y) tokens.
cc_test(
    name = "lstm_learning_test",
    size = "medium",
    srcs = ["lstm_learning_test.cc"],
    deps = [
        ":adam",
        ":linear",
        ":lstm",
        ":parameter_set",
        ":window",
        "//autodiff:var",
        "//autodiff/ops",
        "//base:rng",
        "//tensor",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_binary(
    name = "lstm_benchmark",
    testonly = True,
    srcs = ["lstm_benchmark.cc"],
    tags = ["benchmark"],
    deps = [
        ":adam",
        ":linear",
        ":lstm",
        ":mlp",
        ":parameter_set",
        "//autodiff:var",
        "//autodiff/ops",
        "//base:rng",
        "//tensor",
        "//tensor:gemm",
        "//tensor:gemm_counters",
        "//tensor:random",
        "@com_github_google_benchmark//:benchmark_main",
    ],
)

cc_binary(
    name = "hypernetwork_benchmark",
    testonly = True,
    srcs = ["hypernetwork_benchmark.cc"],
    tags = ["benchmark"],
    deps = [
        ":adapter",
        ":hypernetwork",
        "//autodiff:var",
        "//autodiff/ops",
        "//base:rng",
        "//tensor",
        "//tensor:gemm",
        "//tensor:gemm_counters",
        "//tensor:random",
        "@com_github_google_benchmark//:benchmark_main",
    ],
)

# LoadCheckpoint on arbitrary files: a failed load changes nothing (base/fuzzing.bzl)
ctxrl_fuzz_test(
    name = "checkpoint_fuzz_test",
    srcs = ["checkpoint_fuzz_test.cc"],
    corpus = "fuzz/checkpoint",
    deps = [
        ":adam",
        ":checkpoint",
        ":parameter_set",
        "//base:check",
        "//base:file_io",
        "//tensor",
    ],
)
