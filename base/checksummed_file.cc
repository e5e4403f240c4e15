#include "base/checksummed_file.h"


#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_format.h"
#include "base/file_io.h"
#include "base/status_macros.h"

namespace ctxrl {
namespace {

// "<format>\n<length, 16 hex digits> <checksum, 16 hex digits>\n"
std::string Header(absl::string_view format, absl::string_view contents) {
  return absl::StrFormat("%s\n%016x %016x\n", format, contents.size(), Fnv1a64(contents));
}

}  // namespace

uint64_t Fnv1a64(absl::string_view bytes) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

absl::Status WriteChecksummedFile(const std::string& path, absl::string_view format,
                                  absl::string_view contents) {
  if (format.find('\n') != absl::string_view::npos) {
    return absl::InvalidArgumentError(absl::StrCat("file format '", format, "' has a newline"));
  }
  return WriteFileAtomically(path, absl::StrCat(Header(format, contents), contents));
}

absl::StatusOr<std::string> ReadChecksummedFile(const std::string& path,
                                                absl::string_view format) {
  CTXRL_ASSIGN_OR_RETURN(std::string bytes, ReadFile(path));
  const std::string expected_line = absl::StrCat(format, "\n");
  const size_t header_size = expected_line.size() + 34;  // two 16-digit numbers, space, newline
  if (bytes.size() < header_size || !absl::StartsWith(bytes, expected_line)) {
    return absl::DataLossError(absl::StrCat("'", path, "' is not a ", format, " file (",
                                            bytes.size(), " bytes)"));
  }
  uint64_t length = 0, checksum = 0;
  const absl::string_view numbers(bytes.data() + expected_line.size(), 34);
  if (numbers[16] != ' ' || numbers[33] != '\n' ||
      !absl::SimpleHexAtoi(numbers.substr(0, 16), &length) ||
      !absl::SimpleHexAtoi(numbers.substr(17, 16), &checksum)) {
    return absl::DataLossError(absl::StrCat("'", path, "' has a damaged ", format, " header"));
  }
  const absl::string_view contents = absl::string_view(bytes).substr(header_size);
  if (contents.size() != length) {
    return absl::DataLossError(absl::StrCat("'", path, "' is truncated or extended: ",
                                            contents.size(), " bytes of contents, header says ",
                                            length));
  }
  if (Fnv1a64(contents) != checksum) {
    return absl::DataLossError(absl::StrCat("'", path, "' is corrupted (checksum mismatch)"));
  }
  bytes.erase(0, header_size);
  return bytes;
}

}  // namespace ctxrl
