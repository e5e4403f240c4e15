# File: base/fuzzing.bzl
#
# A fuzz target that is also a regression test (docs/testing.md, "Fuzzing").
#
# `bazel test //...` (gcc, the default build) runs the target's LLVMFuzzerTestOneInput once over
# every file of its corpus: the committed seeds and every input that once crashed it. Under
# `--config=fuzz` (clang, libFuzzer, ASan + UBSan) the same target is a libFuzzer binary:
#
#   bazel build --config=fuzz //nn:checkpoint_fuzz_test
#   bazel-bin-fuzz/nn/checkpoint_fuzz_test -max_total_time=60 /tmp/corpus nn/fuzz/checkpoint

def ctxrl_fuzz_test(name, srcs, deps, corpus, size = "small"):
    """A libFuzzer target over `corpus` (a directory of this package) that is also a cc_test.

    Args:
      name: the target; by convention `<what>_fuzz_test`.
      srcs: the file that defines LLVMFuzzerTestOneInput.
      deps: what it fuzzes.
      corpus: the directory of seed and regression inputs, relative to this package.
      size: the test size of the regression run.
    """
    native.cc_test(
        name = name,
        size = size,
        srcs = srcs,
        # -runs=0: libFuzzer only replays the corpus under `bazel test --config=fuzz`
        args = ["-runs=0", native.package_name() + "/" + corpus],
        data = native.glob([corpus + "/**"]),
        linkopts = select({
            "//base:fuzzing": ["-fsanitize=fuzzer"],
            "//conditions:default": [],
        }),
        tags = ["fuzz"],
        deps = deps + select({
            "//base:fuzzing": [],
            "//conditions:default": ["//base:fuzz_corpus_main"],
        }),
    )
