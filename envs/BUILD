# Contextual environments (DESIGN.md §3). Depends on nothing of ctxrl but base/.
package(default_visibility = ["//:__subpackages__"])

cc_library(
    name = "env",
    srcs = ["env.cc"],
    hdrs = ["env.h"],
    deps = [
        "@com_google_absl//absl/status",
        "@com_google_absl//absl/status:statusor",
        "@com_google_absl//absl/strings",
        "@com_google_absl//absl/types:span",
    ],
)
