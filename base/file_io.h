// File: base/file_io.h
//
// Whole-file I/O for results and checkpoints. Writes are atomic: readers see the old file or
// the new one, never a torn one, and a failure (a full disk, an unwritable directory) leaves
// the old file intact and no temporary behind.
#ifndef CTXRL_BASE_FILE_IO_H_
#define CTXRL_BASE_FILE_IO_H_

#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace ctxrl {

// Writes `contents` to `path` via a temporary file in the same directory: write, fsync, rename
// onto `path`, fsync the directory. Errors come from errno (absl::ErrnoToStatus: e.g.
// ResourceExhausted for a full disk, PermissionDenied, NotFound for a missing directory) and
// name the path.
absl::Status WriteFileAtomically(const std::string& path, absl::string_view contents);

// The whole contents of `path`. Errors from errno, naming the path.
absl::StatusOr<std::string> ReadFile(const std::string& path);

// A path given on a command line: absolute paths unchanged, relative ones taken from the
// directory `bazel run` was started in (BUILD_WORKING_DIRECTORY), else from the current one.
std::string CommandLinePath(const std::string& path);

// mkdir -p: `dir` and every missing parent. Errors from errno, naming the directory that could
// not be created.
absl::Status MakeDirectories(const std::string& dir);

// write(2) on `fd` until all of `contents` is written (short writes and EINTR retried);
// `path` names the file in errors.
absl::Status WriteAll(int fd, absl::string_view contents, const std::string& path);

}  // namespace ctxrl

#endif  // CTXRL_BASE_FILE_IO_H_
