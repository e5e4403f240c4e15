# Cross-cutting helpers: checks, status macros and matchers, the seeded RNG, the progress bar,
# file I/O and protobuf text format (every config parses through text_proto).
package(default_visibility = ["//:__subpackages__"])

cc_library(
    name = "check",
    srcs = ["check.cc"],
    hdrs = ["check.h"],
)

cc_library(
    name = "status_macros",
    hdrs = ["status_macros.h"],
    visibility = ["//visibility:public"],  # part of the public API (docs/autodiff.md)
    deps = [
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
    ],
)

cc_library(
    name = "status_matchers",
    testonly = True,
    hdrs = ["status_matchers.h"],
    deps = [
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_googletest//:gtest",
    ],
)

cc_test(
    name = "check_test",
    size = "small",
    srcs = ["check_test.cc"],
    deps = [
        ":check",
        ":status_macros",
        ":status_matchers",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "rng",
    srcs = ["rng.cc"],
    hdrs = ["rng.h"],
    visibility = ["//visibility:public"],  # part of the public API (docs/autodiff.md)
    deps = [
        ":check",
        "@com_google_absl//absl/types:span",
    ],
)

cc_test(
    name = "rng_test",
    size = "small",
    srcs = ["rng_test.cc"],
    deps = [
        ":rng",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "progress",
    srcs = ["progress.cc"],
    hdrs = ["progress.h"],
)

cc_test(
    name = "progress_test",
    size = "small",
    srcs = ["progress_test.cc"],
    deps = [
        ":progress",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "text_proto",
    srcs = ["text_proto.cc"],
    hdrs = ["text_proto.h"],
    deps = [
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
        "@com_google_protobuf//:protobuf",
    ],
)

cc_test(
    name = "text_proto_test",
    size = "small",
    srcs = ["text_proto_test.cc"],
    deps = [
        ":status_matchers",
        ":text_proto",
        "@com_google_googletest//:gtest_main",
        "@com_google_protobuf//:protobuf",
    ],
)

cc_library(
    name = "file_io",
    srcs = ["file_io.cc"],
    hdrs = ["file_io.h"],
    deps = [
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_library(
    name = "checksummed_file",
    srcs = ["checksummed_file.cc"],
    hdrs = ["checksummed_file.h"],
    deps = [
        ":file_io",
        ":status_macros",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/strings:str_format",
    ],
)

cc_test(
    name = "checksummed_file_test",
    size = "small",
    srcs = ["checksummed_file_test.cc"],
    deps = [
        ":checksummed_file",
        ":file_io",
        ":status_matchers",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "file_lock",
    srcs = ["file_lock.cc"],
    hdrs = ["file_lock.h"],
    deps = [
        ":file_io",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "file_lock_test",
    size = "small",
    srcs = ["file_lock_test.cc"],
    deps = [
        ":file_lock",
        ":status_matchers",
        "@com_google_absl//absl/strings",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_library(
    name = "heap_counter",
    testonly = True,
    srcs = ["heap_counter.cc"],
    hdrs = ["heap_counter.h"],
    # replaces operator new/delete; gcc flags the pair falsely
    copts = ["-Wno-mismatched-new-delete"],
    alwayslink = True,
)

cc_library(
    name = "command_line",
    srcs = ["command_line.cc"],
    hdrs = ["command_line.h"],
    deps = [
        ":check",
        "@com_google_absl//absl/flags:flag",
        "@com_google_absl//absl/flags:parse",
        "@com_google_absl//absl/flags:usage",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/strings",
    ],
)

cc_test(
    name = "command_line_test",
    size = "small",
    srcs = ["command_line_test.cc"],
    deps = [
        ":command_line",
        ":status_matchers",
        "@com_google_absl//absl/flags:flag",
        "@com_google_absl//absl/status",
        "@com_google_googletest//:gtest_main",
    ],
)

# --config=fuzz (.bazelrc): fuzz targets link libFuzzer instead of fuzz_corpus_main
config_setting(
    name = "fuzzing",
    define_values = {"ctxrl_fuzz": "1"},
)

cc_library(
    name = "fuzz_corpus_main",
    testonly = True,
    srcs = ["fuzz_corpus_main.cc"],
)
