# Evaluation (DESIGN.md §1, §6): zero-shot statistics, context-representation analysis,
# the results format and the `aggregate` report tool.
package(default_visibility = ["//:__subpackages__"])

cc_library(
    name = "statistics",
    srcs = ["statistics.cc"],
    hdrs = ["statistics.h"],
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
    deps = [
        ":statistics",
        "//base:rng",
        "//base:status_matchers",
        "@com_google_absl//absl/status",
        "@com_google_googletest//:gtest_main",
    ],
)

proto_library(
    name = "results_proto",
    srcs = ["results.proto"],
)

cc_proto_library(
    name = "results_cc_proto",
    deps = [":results_proto"],
)

cc_library(
    name = "results_io",
    srcs = ["results_io.cc"],
    hdrs = ["results_io.h"],
    deps = [
        ":results_cc_proto",
        "//base:status_macros",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "results_io_test",
    size = "small",
    srcs = ["results_io_test.cc"],
    deps = [
        ":results_cc_proto",
        ":results_io",
        "//base:status_matchers",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
        "@com_google_googletest//:gtest_main",
    ],
)
