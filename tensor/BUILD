# The CPU tensor core (docs/architecture.md): float32 tensors (double for gradient checks), Eigen
# kernels, a caching allocator and a thread pool.
# Targets marked public are the API other workspaces depend on (docs/autodiff.md).

package(default_visibility = ["//:__subpackages__"])

cc_library(
    name = "shape",
    srcs = ["shape.cc"],
    hdrs = ["shape.h"],
    deps = [
        "//base:check",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
    ],
)

cc_library(
    name = "allocator",
    srcs = ["allocator.cc"],
    hdrs = ["allocator.h"],
    deps = ["//base:check"],
)

cc_library(
    name = "tensor",
    srcs = ["tensor.cc"],
    hdrs = ["tensor.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":allocator",
        ":shape",
        "//base:check",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
        "@eigen",
    ],
)

cc_test(
    name = "tensor_test",
    size = "small",
    srcs = ["tensor_test.cc"],
    deps = [
        ":allocator",
        ":tensor",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "gemm",
    srcs = ["gemm.cc"],
    hdrs = ["gemm.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":spin_team",
        ":tensor",
        "//base:check",
        "@com_google_absl//absl/functional:function_ref",
        "@eigen",
    ],
)

cc_test(
    name = "gemm_test",
    size = "small",
    srcs = ["gemm_test.cc"],
    deps = [
        ":gemm",
        ":random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "gemm_counters",
    testonly = True,
    hdrs = ["gemm_counters.h"],
    deps = [
        ":gemm",
        "@com_github_google_benchmark//:benchmark",
    ],
)

cc_binary(
    name = "gemm_benchmark",
    testonly = True,
    srcs = ["gemm_benchmark.cc"],
    tags = ["benchmark"],
    deps = [
        ":gemm",
        ":random",
        "@com_github_google_benchmark//:benchmark_main",
        "@openblas",
    ],
)

cc_library(
    name = "broadcast",
    srcs = ["broadcast.cc"],
    hdrs = ["broadcast.h"],
    deps = [
        ":tensor",
        "//base:check",
        "@eigen",
    ],
)

cc_library(
    name = "reduce",
    srcs = ["reduce.cc"],
    hdrs = ["reduce.h"],
    deps = [
        ":broadcast",
        ":tensor",
        "//base:check",
    ],
)

cc_library(
    name = "softmax",
    srcs = ["softmax.cc"],
    hdrs = ["softmax.h"],
    deps = [
        ":broadcast",
        ":reduce",
        ":tensor",
    ],
)

cc_library(
    name = "shape_ops",
    srcs = ["shape_ops.cc"],
    hdrs = ["shape_ops.h"],
    deps = [
        ":reduce",
        ":tensor",
        "//base:check",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "kernels_test",
    size = "small",
    srcs = ["kernels_test.cc"],
    deps = [
        ":broadcast",
        ":random",
        ":reduce",
        ":shape_ops",
        ":softmax",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "random",
    srcs = ["random.cc"],
    hdrs = ["random.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":tensor",
        "//base:rng",
    ],
)

cc_library(
    name = "thread_pool",
    srcs = ["thread_pool.cc"],
    hdrs = ["thread_pool.h"],
    deps = ["//base:check"],
)

cc_library(
    name = "spin_team",
    srcs = ["spin_team.cc"],
    hdrs = ["spin_team.h"],
    linkopts = ["-pthread"],
    deps = ["//base:check"],
)

cc_test(
    name = "spin_team_test",
    size = "small",
    srcs = ["spin_team_test.cc"],
    deps = [
        ":spin_team",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_test(
    name = "thread_pool_test",
    size = "small",
    srcs = ["thread_pool_test.cc"],
    deps = [
        ":thread_pool",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "exact_math",
    hdrs = ["exact_math.h"],
    visibility = ["//visibility:public"],
)

cc_test(
    name = "exact_math_test",
    size = "small",
    srcs = ["exact_math_test.cc"],
    deps = [
        ":exact_math",
        "//base:rng",
        "@com_google_googletest//:gtest_main",
        "@eigen",
    ],
)
