# A consumer of ctxrl's public API: only //visibility:public targets of @ctxrl are direct deps.

cc_test(
    name = "fit_line_test",
    size = "small",
    srcs = ["fit_line_test.cc"],
    deps = [
        "@ctxrl//autodiff:compiled_graph",
        "@ctxrl//autodiff:var",
        "@ctxrl//autodiff/ops",
        "@ctxrl//nn:adam",
        "@ctxrl//tensor",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_test(
    name = "smooth_abs_gradient_test",
    size = "small",
    srcs = ["smooth_abs_gradient_test.cc"],
    deps = [
        "@ctxrl//autodiff:gradient_check",
        "@ctxrl//autodiff:var",
        "@ctxrl//autodiff/ops",
        "@ctxrl//base:rng",
        "@ctxrl//tensor",
        "@ctxrl//tensor:random",
        "@com_google_googletest//:gtest_main",
    ],
)

cc_test(
    name = "numerics_fingerprint_test",
    size = "small",
    srcs = ["numerics_fingerprint_test.cc"],
    data = ["@ctxrl//nn:testdata/numerics_fingerprint.txt"],
    deps = [
        "@ctxrl//nn:numerics_fingerprint",
        "@com_google_absl//absl/status",
        "@com_google_googletest//:gtest_main",
    ],
)
