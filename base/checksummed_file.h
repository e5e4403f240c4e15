// File: base/checksummed_file.h
//
// Files that say what they hold and prove they are whole: a format line, the length and an
// FNV-1a checksum of the contents, then the contents. Written atomically (base/file_io.h), so
// a crash leaves the old file or the new one; a file damaged afterwards (a torn copy, a
// flipped bit, another program's file) reads as DataLoss, never as wrong contents.
#ifndef CTXRL_BASE_CHECKSUMMED_FILE_H_
#define CTXRL_BASE_CHECKSUMMED_FILE_H_

#include <cstdint>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"

namespace ctxrl {

// FNV-1a, 64 bit.
uint64_t Fnv1a64(absl::string_view bytes);

// Writes `contents` under `format` (one line, e.g. "ctxrl.rl.RunState/1") to `path`
// atomically. Errors as WriteFileAtomically's; InvalidArgument for a format with a newline.
absl::Status WriteChecksummedFile(const std::string& path, absl::string_view format,
                                  absl::string_view contents);

// The contents WriteChecksummedFile wrote. Errors: errno-based ones (NotFound, ...) from
// reading; DataLoss naming the file when it is not a `format` file, is truncated or fails its
// checksum.
absl::StatusOr<std::string> ReadChecksummedFile(const std::string& path,
                                                absl::string_view format);

}  // namespace ctxrl

#endif  // CTXRL_BASE_CHECKSUMMED_FILE_H_
