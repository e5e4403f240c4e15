# Private helpers of //eval/oracle.
package(default_visibility = ["//eval/oracle:__subpackages__"])

cc_library(
    name = "convex_polygon",
    srcs = ["convex_polygon.cc"],
    hdrs = ["convex_polygon.h"],
    deps = ["//base:check"],
)

cc_test(
    name = "convex_polygon_test",
    size = "small",
    srcs = ["convex_polygon_test.cc"],
    deps = [
        ":convex_polygon",
        "@com_google_googletest//:gtest_main",
    ],
)
