# The RunResult schema and its atomic I/O, and how a run is scored: written by rl (the trainer),
# read by eval (reports). Below rl, so that eval's experiment binaries can depend on rl.
package(default_visibility = ["//:__subpackages__"])

exports_files(["results.proto"])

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
        "//base:file_io",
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

cc_library(
    name = "scoring",
    srcs = ["scoring.cc"],
    hdrs = ["scoring.h"],
    deps = [
        ":results_cc_proto",
        "//base:check",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "scoring_test",
    size = "small",
    srcs = ["scoring_test.cc"],
    deps = [
        ":results_cc_proto",
        ":scoring",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "run_text",
    srcs = ["run_text.cc"],
    hdrs = ["run_text.h"],
    deps = [
        ":results_cc_proto",
        ":scoring",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/strings:str_format",
    ],
)

cc_test(
    name = "run_text_test",
    size = "small",
    srcs = ["run_text_test.cc"],
    deps = [
        ":results_cc_proto",
        ":run_text",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "run_printing",
    srcs = ["run_printing.cc"],
    hdrs = ["run_printing.h"],
    deps = [
        ":results_cc_proto",
        ":scoring",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/strings:str_format",
    ],
)

cc_test(
    name = "run_printing_test",
    size = "small",
    srcs = ["run_printing_test.cc"],
    deps = [
        ":results_cc_proto",
        ":run_printing",
        "@com_google_googletest//:gtest_main",
    ],
)

# A RunResult file as text: bazel run //results:show -- FILE (tests/show_test.sh).
cc_binary(
    name = "show",
    srcs = ["show_main.cc"],
    deps = [
        ":results_cc_proto",
        ":results_io",
        ":run_text",
        "//base:command_line",
        "//base:file_io",
        "//base:text_proto",
        "@com_google_absl//absl/flags:flag",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)
