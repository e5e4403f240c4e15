#include "base/checksummed_file.h"

#include <string>

#include "base/file_io.h"
#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace ctxrl {
namespace {

using ::ctxrl::testing::StatusIs;
using ::testing::HasSubstr;

std::string TempPath(const std::string& name) { return ::testing::TempDir() + "/" + name; }

TEST(ChecksummedFileTest, RoundTripsAnyBytes) {
  const std::string path = TempPath("round_trip");
  const std::string contents("binary\0\n\xff contents", 19);
  ASSERT_OK(WriteChecksummedFile(path, "test.Format/1", contents));
  ASSERT_OK_AND_ASSIGN(const std::string read, ReadChecksummedFile(path, "test.Format/1"));
  EXPECT_EQ(read, contents);
  ASSERT_OK(WriteChecksummedFile(path, "test.Format/1", ""));
  ASSERT_OK_AND_ASSIGN(const std::string empty, ReadChecksummedFile(path, "test.Format/1"));
  EXPECT_EQ(empty, "");
}

TEST(ChecksummedFileTest, DamagedTruncatedOrForeignFilesAreDataLoss) {
  const std::string path = TempPath("damaged");
  ASSERT_OK(WriteChecksummedFile(path, "test.Format/1", std::string(1000, 'x')));
  ASSERT_OK_AND_ASSIGN(std::string bytes, ReadFile(path));
  std::string flipped = bytes;
  flipped[flipped.size() - 10] ^= 0x01;
  ASSERT_OK(WriteFileAtomically(path, flipped));
  EXPECT_THAT(ReadChecksummedFile(path, "test.Format/1"),
              StatusIs(absl::StatusCode::kDataLoss, HasSubstr("checksum")));
  ASSERT_OK(WriteFileAtomically(path, bytes.substr(0, bytes.size() / 2)));
  EXPECT_THAT(ReadChecksummedFile(path, "test.Format/1"),
              StatusIs(absl::StatusCode::kDataLoss, HasSubstr("truncated")));
  ASSERT_OK(WriteFileAtomically(path, bytes.substr(0, 10)));
  EXPECT_THAT(ReadChecksummedFile(path, "test.Format/1"),
              StatusIs(absl::StatusCode::kDataLoss, HasSubstr("not a test.Format/1 file")));
  ASSERT_OK(WriteFileAtomically(path, bytes));
  EXPECT_THAT(ReadChecksummedFile(path, "other.Format/1"),
              StatusIs(absl::StatusCode::kDataLoss, HasSubstr("not a other.Format/1 file")));
  EXPECT_THAT(ReadChecksummedFile(TempPath("missing"), "test.Format/1"),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("missing")));
}

}  // namespace
}  // namespace ctxrl
