# The documentation; results.md is written by //eval/reproduction:report and checked by its
# test.
exports_files(["results.md"])
