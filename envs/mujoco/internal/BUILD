# Private helpers of the MuJoCo environments.
package(default_visibility = ["//envs/mujoco:__subpackages__"])

cc_library(
    name = "mjcf_edit",
    srcs = ["mjcf_edit.cc"],
    hdrs = ["mjcf_edit.h"],
    deps = [
        "//base:check",
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/strings:str_format",
    ],
)

cc_test(
    name = "mjcf_edit_test",
    size = "small",
    srcs = ["mjcf_edit_test.cc"],
    deps = [
        ":mjcf_edit",
        "//base:status_matchers",
        "@com_google_googletest//:gtest_main",
    ],
)
