# File: ctxrl_deps.bzl
#
# Every external repository ctxrl builds against, as one macro, so that ctxrl's own WORKSPACE
# and the WORKSPACE of a project that depends on ctxrl declare the same set:
#
#   local_repository(name = "ctxrl", path = "/path/to/ctxrl")
#   load("@ctxrl//:ctxrl_deps.bzl", "ctxrl_dependencies")
#   ctxrl_dependencies(ctxrl_path = "/path/to/ctxrl")
#
# All of them are local directories (Debian 12 packages under /usr, or small shim repos in
# ctxrl's third_party/), so nothing is downloaded. Repository names mirror upstream ones, so
# ctxrl's BUILD files keep upstream-style labels (@com_google_absl//absl/strings).
#
# No load() here: it would need a repository that this macro itself declares.

def _ctxrl_file(target):
    # Label() resolves against the repository holding this .bzl: "//third_party:x" inside
    # ctxrl, "@ctxrl//third_party:x" from a consumer. new_local_repository takes a string.
    return str(Label(target))

def _ctxrl_subdir_impl(repository_ctx):
    # ctxrl's root, wherever Bazel unpacked it, then the shim's directory below it
    directory = repository_ctx.path(Label("//:ctxrl_deps.bzl")).dirname
    for name in repository_ctx.attr.subdir.split("/"):
        directory = directory.get_child(name)  # Bazel 4.2's get_child takes one name
    for entry in directory.readdir():
        repository_ctx.symlink(entry, entry.basename)

# A local_repository whose directory is found through this file's label instead of a path: for
# a ctxrl fetched by http_archive, whose place in the output base a WORKSPACE cannot spell.
_ctxrl_subdir_repository = repository_rule(
    implementation = _ctxrl_subdir_impl,
    attrs = {"subdir": attr.string(mandatory = True)},
    local = True,
)

def _shim_repository(name, ctxrl_path, subdir):
    if ctxrl_path == None:
        _ctxrl_subdir_repository(name = name, subdir = subdir)
    else:
        # local_repository paths are relative to the root of the workspace being built, not
        # to this file, hence the explicit prefix
        native.local_repository(
            name = name,
            path = subdir if ctxrl_path == "." else ctxrl_path + "/" + subdir,
        )

def ctxrl_dependencies(ctxrl_path = "."):
    """Declares the repositories ctxrl's BUILD files refer to.

    Args:
      ctxrl_path: ctxrl's checkout, absolute or relative to the calling workspace's root:
        "." inside ctxrl, the `path` of its local_repository from another workspace, or None
        when @ctxrl comes from an http_archive (its third_party/ is then found by label).
    """

    # @rules_cc: Bazel 4.2's @bazel_tools//tools/cpp itself loads
    # @rules_cc//cc:defs.bzl, whose default definition is an http_archive.
    # Debian's bazel-rules-cc (0.0.4) is too new for Bazel 4.2, so use a tiny
    # in-tree shim that re-exports the native rules.
    _shim_repository("rules_cc", ctxrl_path, "third_party/rules_cc")

    # Replaces Bazel 4.2's http_archive @remote_coverage_tools (the Java
    # CoverageOutputGenerator): every *_test depends on its
    # :coverage_report_generator, and `bazel coverage` runs its :lcov_merger.
    _shim_repository("remote_coverage_tools", ctxrl_path, "third_party/remote_coverage_tools")

    # Rule sets shipped by Debian (bazel-rules-java, bazel-rules-proto,
    # bazel-skylib). @platforms already defaults to /usr/share/bazel/platforms.
    native.local_repository(
        name = "rules_java",
        path = "/usr/share/bazel/rules/java",
    )

    native.local_repository(
        name = "bazel_skylib",
        path = "/usr/share/bazel/tools/skylib",
    )

    native.local_repository(
        name = "rules_proto",
        path = "/usr/share/bazel/rules/proto",
    )

    # Eigen 3.4.0 (libeigen3-dev): header-only, includes the unsupported/ Tensor module.
    native.new_local_repository(
        name = "eigen",
        build_file = _ctxrl_file("//third_party:eigen.BUILD"),
        path = "/usr/include/eigen3",
    )

    # Protobuf 3.21.12 (libprotobuf-dev + protobuf-compiler). Provides the labels
    # Bazel 4's native proto rules look for by default:
    #   --proto_compiler=@com_google_protobuf//:protoc
    #   --proto_toolchain_for_cc=@com_google_protobuf//:cc_toolchain
    native.new_local_repository(
        name = "com_google_protobuf",
        build_file = _ctxrl_file("//third_party:protobuf.BUILD"),
        path = "/usr",
    )

    # Abseil 20220623 (libabsl-dev), shared libraries, upstream-style labels
    # (@com_google_absl//absl/strings:str_format, //absl/flags:parse, ...).
    _shim_repository("com_google_absl", ctxrl_path, "third_party/system_absl")

    # GoogleTest / GoogleMock 1.12.1 (libgtest-dev, libgmock-dev): static archives.
    _shim_repository("com_google_googletest", ctxrl_path, "third_party/system_gtest")

    # Google Benchmark 1.7.1 (libbenchmark-dev).
    _shim_repository("com_github_google_benchmark", ctxrl_path, "third_party/system_benchmark")

    # MuJoCo 2.2.2 (libmujoco-dev).
    _shim_repository("mujoco", ctxrl_path, "third_party/system_mujoco")

    # OpenBLAS (libopenblas-dev): only the peer in //tensor:gemm_benchmark. No library links it:
    # its kernels are chosen per CPU at load time, so results would depend on the machine.
    _shim_repository("openblas", ctxrl_path, "third_party/system_openblas")
