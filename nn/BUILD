# Neural-network building blocks: parameters, initialisation, layers, optimizers.
package(default_visibility = ["//:__subpackages__"])

cc_library(
    name = "parameter_set",
    srcs = ["parameter_set.cc"],
    hdrs = ["parameter_set.h"],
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
    deps = [
        "//autodiff:var",
        "//base:check",
        "//tensor",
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
        "//autodiff/ops",
        "//base:rng",
        ":adam",
        ":init",
        "//tensor:random",
        "@com_google_absl//absl/flags:flag",
        "@com_google_absl//absl/flags:parse",
    ],
)
