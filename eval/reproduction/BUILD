# The reproduction of the paper's Table 2 (README.md here): the ledger of finished runs, the
# paper's numbers as data, and the report that one command regenerates from them.
load("//eval:copts.bzl", "EIGEN_COPTS")

package(default_visibility = ["//:__subpackages__"])

proto_library(
    name = "ledger_proto",
    srcs = ["ledger.proto"],
)

cc_proto_library(
    name = "ledger_cc_proto",
    deps = [":ledger_proto"],
)

proto_library(
    name = "paper_proto",
    srcs = ["paper.proto"],
)

cc_proto_library(
    name = "paper_cc_proto",
    deps = [":paper_proto"],
)

cc_library(
    name = "ledger",
    srcs = ["ledger.cc"],
    hdrs = ["ledger.h"],
    deps = [
        ":ledger_cc_proto",
        "//base:file_io",
        "//base:status_macros",
        "//base:text_proto",
        "//results:results_cc_proto",
        "//results:results_io",
        "//results:scoring",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "ledger_test",
    size = "small",
    srcs = ["ledger_test.cc"],
    deps = [
        ":ledger",
        "//base:status_matchers",
        "//results:results_io",
        "//results:scoring",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_binary(
    name = "add_run",
    srcs = ["add_run_main.cc"],
    deps = [
        ":ledger",
        "//base:command_line",
        "//base:file_io",
        "//base:status_macros",
        "//results:results_io",
        "@com_google_absl//absl/flags:flag",
        "@com_google_absl//absl/flags:parse",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
    ],
)

cc_library(
    name = "reproduction_report",
    srcs = ["reproduction_report.cc"],
    hdrs = ["reproduction_report.h"],
    copts = EIGEN_COPTS,
    deps = [
        ":ledger",
        ":ledger_cc_proto",
        ":paper_cc_proto",
        "//base:status_macros",
        "//base:text_proto",
        "//contextual:run_config_cc_proto",
        "//eval:report",
        "//eval:statistics",
        "//results:results_cc_proto",
        "//results:scoring",
        "//contextual:run_config",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "reproduction_report_test",
    size = "small",
    srcs = ["reproduction_report_test.cc"],
    copts = EIGEN_COPTS,
    deps = [
        ":ledger",
        ":reproduction_report",
        "//base:status_matchers",
        "//results:scoring",
        "@com_google_absl//absl/strings",
        "@com_google_googletest//:gtest_main",
    ],
)
cc_binary(
    name = "report",
    srcs = ["report_main.cc"],
    copts = EIGEN_COPTS,
    deps = [
        ":ledger",
        ":reproduction_report",
        "//base:command_line",
        "//base:file_io",
        "//base:status_macros",
        "//base:text_proto",
        "//eval/oracle:oracle_scores",
        "//results:scoring",
        "@com_google_absl//absl/flags:flag",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
    ],
)

# The committed report is the one the command writes from the committed ledger.
sh_test(
    name = "report_test",
    size = "small",
    srcs = ["report_test.sh"],
    args = ["$(location :report)"],
    data = [
        ":report",
        "grid.txtpb",
        "paper_table2.txtpb",
        "//docs:results.md",
    ] + glob([
        "ledger/**",
        "tables/*.csv",
        "oracle.txtpb",
    ]),
)
