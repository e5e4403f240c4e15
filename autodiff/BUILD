# Reverse-mode autodiff (docs/architecture.md): the eager engine, op definitions in ops/, and the
# finite-difference gradient check every op is tested with.
# Targets marked public are the API other workspaces depend on (docs/autodiff.md).

package(default_visibility = ["//:__subpackages__"])

# Var/Node, Backward, NoGradScope (var.h) and the op-definition API (op.h): one engine.
cc_library(
    name = "var",
    srcs = [
        "op.cc",
        "var.cc",
    ],
    hdrs = [
        "op.h",
        "var.h",
    ],
    visibility = ["//visibility:public"],
    deps = [
        "//base:check",
        "//tensor",
        "//tensor:broadcast",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "var_test",
    size = "small",
    srcs = ["var_test.cc"],
    deps = [
        ":var",
        "//autodiff/ops",
        "//base:rng",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "gradient_check",
    testonly = True,
    # public: a consumer checks the gradients of its own functions with it
    visibility = ["//visibility:public"],
    srcs = ["gradient_check.cc"],
    hdrs = ["gradient_check.h"],
    deps = [
        ":var",
        "//autodiff/ops:arithmetic",
        "//autodiff/ops:reduce",
        "//base:check",
        "//base:rng",
        "//tensor",
        "//tensor:random",
        "@com_google_absl//absl/strings",
        "@com_google_googletest//:gtest",
    ],
)

cc_library(
    name = "compiled_graph",
    srcs = ["compiled_graph.cc"],
    hdrs = ["compiled_graph.h"],
    visibility = ["//visibility:public"],
    deps = [
        ":var",
        "//base:check",
        "//tensor",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "compiled_graph_test",
    size = "small",
    srcs = ["compiled_graph_test.cc"],
    deps = [
        ":compiled_graph",
        "//autodiff/ops",
        "//base:rng",
        "//base:status_matchers",
        "//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)
