# Autodiff ops: each a free function with its forward and (accumulating) backward rule.
# Op libraries are alwayslink so that every registered op is visible to the coverage test.
# Targets marked public are the API other workspaces depend on (docs/autodiff.md).

package(default_visibility = ["//:__subpackages__"])

OP_DEPS = [
    "//autodiff:var",
    "//base:check",
    "//tensor",
    "//tensor:broadcast",
]

cc_library(
    name = "arithmetic",
    srcs = ["arithmetic.cc"],
    hdrs = ["arithmetic.h"],
    alwayslink = 1,
    deps = OP_DEPS,
)

cc_library(
    name = "unary",
    hdrs = ["internal/unary.h"],
    visibility = ["//autodiff:__subpackages__"],
    deps = ["//autodiff:var"],
)

cc_library(
    name = "activation",
    srcs = ["activation.cc"],
    hdrs = ["activation.h"],
    alwayslink = 1,
    deps = OP_DEPS + [
        ":unary",
        "//tensor:exact_math",
    ],
)

cc_library(
    name = "math",
    srcs = ["math.cc"],
    hdrs = ["math.h"],
    # GCC 12 reports false "used uninitialized" inside its AVX-512 intrinsics
    # (`_mm512_undefined_ps()`) when Eigen's vectorised pow (the Pow op) inlines here
    copts = ["-Wno-uninitialized"],
    alwayslink = 1,
    deps = OP_DEPS + [
        ":unary",
        "//tensor:exact_math",
    ],
)

cc_library(
    name = "matmul",
    srcs = ["matmul.cc"],
    hdrs = ["matmul.h"],
    alwayslink = 1,
    deps = OP_DEPS + ["//tensor:gemm"],
)

cc_library(
    name = "reduce",
    srcs = ["reduce.cc"],
    hdrs = ["reduce.h"],
    alwayslink = 1,
    deps = OP_DEPS + [
        ":arithmetic",
        "//tensor:reduce",
    ],
)

cc_library(
    name = "softmax",
    srcs = ["softmax.cc"],
    hdrs = ["softmax.h"],
    alwayslink = 1,
    deps = OP_DEPS + [
        ":arithmetic",
        "//tensor:reduce",
        "//tensor:softmax",
    ],
)

cc_library(
    name = "shape",
    srcs = ["shape.cc"],
    hdrs = ["shape.h"],
    alwayslink = 1,
    deps = OP_DEPS + ["//tensor:shape_ops"],
)

cc_library(
    name = "loss",
    srcs = ["loss.cc"],
    hdrs = ["loss.h"],
    deps = [
        ":arithmetic",
        ":math",
        ":reduce",
        "//autodiff:var",
    ],
)

# Everything, for code that uses many ops.
cc_library(
    name = "ops",
    hdrs = ["ops.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":activation",
        ":arithmetic",
        ":loss",
        ":math",
        ":matmul",
        ":reduce",
        ":shape",
        ":softmax",
    ],
)

cc_test(
    name = "ops_gradient_test",
    size = "small",
    srcs = ["ops_gradient_test.cc"],
    deps = [
        ":ops",
        "//autodiff:gradient_check",
        "//autodiff:var",
        "//base:rng",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)
