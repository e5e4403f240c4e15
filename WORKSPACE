workspace(name = "ctxrl")

# -----------------------------------------------------------------------------
# Fully offline workspace for Debian 12's bazel-bootstrap (Bazel 4.2.3).
# Every external repository below is a local directory: either a Debian
# package's install path (/usr/...) or a small shim repo inside this tree.
# Nothing here uses http_archive/git_repository, so nothing is downloaded.
# Repository names mirror upstream ones so a later switch to source builds
# only has to change this file, not the BUILD files.
# -----------------------------------------------------------------------------

# @rules_cc: Bazel 4.2's @bazel_tools//tools/cpp itself loads
# @rules_cc//cc:defs.bzl, whose default definition is an http_archive.
# Debian's bazel-rules-cc (0.0.4) is too new for Bazel 4.2, so use a tiny
# in-tree shim that re-exports the native rules.
local_repository(
    name = "rules_cc",
    path = "third_party/rules_cc",
)

# Replaces Bazel 4.2's http_archive @remote_coverage_tools (the Java
# CoverageOutputGenerator): every *_test depends on its
# :coverage_report_generator, and `bazel coverage` runs its :lcov_merger.
local_repository(
    name = "remote_coverage_tools",
    path = "third_party/remote_coverage_tools",
)

# Rule sets shipped by Debian (bazel-rules-java, bazel-rules-proto,
# bazel-skylib). @platforms already defaults to /usr/share/bazel/platforms.
local_repository(
    name = "rules_java",
    path = "/usr/share/bazel/rules/java",
)

local_repository(
    name = "bazel_skylib",
    path = "/usr/share/bazel/tools/skylib",
)

local_repository(
    name = "rules_proto",
    path = "/usr/share/bazel/rules/proto",
)

# Eigen 3.4.0 (libeigen3-dev): header-only, includes the unsupported/ Tensor module.
new_local_repository(
    name = "eigen",
    build_file = "//third_party:eigen.BUILD",
    path = "/usr/include/eigen3",
)

# Protobuf 3.21.12 (libprotobuf-dev + protobuf-compiler). Provides the labels
# Bazel 4's native proto rules look for by default:
#   --proto_compiler=@com_google_protobuf//:protoc
#   --proto_toolchain_for_cc=@com_google_protobuf//:cc_toolchain
new_local_repository(
    name = "com_google_protobuf",
    build_file = "//third_party:protobuf.BUILD",
    path = "/usr",
)

# Abseil 20220623 (libabsl-dev), shared libraries, upstream-style labels
# (@com_google_absl//absl/strings:str_format, //absl/flags:parse, ...).
local_repository(
    name = "com_google_absl",
    path = "third_party/system_absl",
)

# GoogleTest / GoogleMock 1.12.1 (libgtest-dev, libgmock-dev): static archives.
local_repository(
    name = "com_google_googletest",
    path = "third_party/system_gtest",
)

# Google Benchmark 1.7.1 (libbenchmark-dev).
local_repository(
    name = "com_github_google_benchmark",
    path = "third_party/system_benchmark",
)

# MuJoCo 2.2.2 (libmujoco-dev).
local_repository(
    name = "mujoco",
    path = "third_party/system_mujoco",
)

# OpenBLAS (libopenblas-dev): only for the Eigen-vs-BLAS GEMM benchmark.
local_repository(
    name = "openblas",
    path = "third_party/system_openblas",
)
