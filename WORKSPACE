workspace(name = "ctxrl")

# -----------------------------------------------------------------------------
# Fully offline workspace for Debian 12's bazel-bootstrap (Bazel 4.2.3).
# Every external repository is a local directory: either a Debian
# package's install path (/usr/...) or a small shim repo inside this tree.
# Nothing here uses http_archive/git_repository, so nothing is downloaded.
# Repository names mirror upstream ones so a later switch to source builds
# only has to change ctxrl_deps.bzl, not the BUILD files.
#
# The list itself is in ctxrl_deps.bzl, so that a workspace depending on ctxrl
# declares the same repositories with one call (docs/autodiff.md,
# examples/autodiff_consumer/). The .bzl uses only native rules, so loading it
# needs no repository that it declares itself.
# -----------------------------------------------------------------------------

load("//:ctxrl_deps.bzl", "ctxrl_dependencies")

ctxrl_dependencies()
