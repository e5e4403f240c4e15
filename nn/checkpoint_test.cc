#include "nn/checkpoint.h"

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <csignal>

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "autodiff/ops/ops.h"
#include "base/file_io.h"
#include "base/rng.h"
#include "base/status_matchers.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "nn/mlp.h"
#include "tensor/random.h"

namespace ctxrl::nn {
namespace {

using autodiff::Var;
using ::ctxrl::testing::StatusIs;
using tensor::Tensor;
using ::testing::HasSubstr;

std::string TempPath(const std::string& name) {
  const char* dir = std::getenv("TEST_TMPDIR");
  return std::string(dir != nullptr ? dir : "/tmp") + "/" + name;
}

std::vector<uint32_t> Bits(const Tensor& t) {
  std::vector<uint32_t> out(static_cast<size_t>(t.size()));
  std::memcpy(out.data(), t.data(), out.size() * sizeof(uint32_t));
  return out;
}

std::vector<std::vector<uint32_t>> AllBits(const ParameterSet& p, const Adam& adam) {
  std::vector<std::vector<uint32_t>> out;
  for (const auto& e : p.entries()) out.push_back(Bits(e.var.value()));
  for (const Adam::State& s : adam.state()) {
    out.push_back(Bits(s.m));
    out.push_back(Bits(s.v));
    out.push_back({static_cast<uint32_t>(s.step)});
  }
  return out;
}

// A few Adam steps on a random regression, so that parameters and moments are non-trivial.
void Train(const Mlp& mlp, Adam& adam, int steps, uint64_t seed) {
  Rng rng(seed);
  for (int i = 0; i < steps; ++i) {
    adam.ZeroGrad();
    const Var x = Var::Constant(tensor::RandomNormal<float>({16, 3}, rng));
    const Var y = Var::Constant(tensor::RandomNormal<float>({16, 2}, rng));
    autodiff::Mse(mlp.Forward(x), y).Backward();
    adam.Step();
  }
}

struct Model {
  explicit Model(uint64_t seed, std::vector<int64_t> sizes = {3, 8, 2})
      : rng(seed), mlp(sizes, rng), adam(mlp.parameters().vars(), AdamOptions()) {}
  Rng rng;
  Mlp mlp;
  Adam adam;
};

TEST(CheckpointTest, RoundTripIsBitExactAndTrainingContinuesIdentically) {
  Model a(1), b(2);
  Train(a.mlp, a.adam, 5, 10);
  const std::string path = TempPath("round_trip.ckpt");
  ASSERT_OK(SaveCheckpoint(path, a.mlp.parameters(), {{"fm", &a.adam}}));
  ASSERT_OK(LoadCheckpoint(path, b.mlp.parameters(), {{"fm", &b.adam}}));
  EXPECT_EQ(AllBits(a.mlp.parameters(), a.adam), AllBits(b.mlp.parameters(), b.adam));
  Train(a.mlp, a.adam, 3, 11);
  Train(b.mlp, b.adam, 3, 11);
  EXPECT_EQ(AllBits(a.mlp.parameters(), a.adam), AllBits(b.mlp.parameters(), b.adam));
  // no temporary file is left behind
  EXPECT_NE(::access((path + ".tmp." + std::to_string(::getpid()) + ".0").c_str(), F_OK), 0);
}

TEST(CheckpointTest, MismatchesNameTheFirstDifferenceAndChangeNothing) {
  Model a(1);
  Train(a.mlp, a.adam, 2, 3);
  const std::string path = TempPath("mismatch.ckpt");
  ASSERT_OK(SaveCheckpoint(path, a.mlp.parameters(), {{"fm", &a.adam}}));

  Model wider(2, {3, 9, 2});
  const auto before = AllBits(wider.mlp.parameters(), wider.adam);
  EXPECT_THAT(
      LoadCheckpoint(path, wider.mlp.parameters(), {{"fm", &wider.adam}}),
      StatusIs(
          absl::StatusCode::kFailedPrecondition,
          HasSubstr("parameter '0.weight' has shape [8, 3] in the checkpoint but [9, 3] here")));
  EXPECT_EQ(AllBits(wider.mlp.parameters(), wider.adam), before);

  Model deeper(3, {3, 8, 2, 2});
  EXPECT_THAT(
      LoadCheckpoint(path, deeper.mlp.parameters()),
      StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("'2.weight' (#4) is missing")));
  Model shallow(4, {3, 8});
  EXPECT_THAT(LoadCheckpoint(path, shallow.mlp.parameters()),
              StatusIs(absl::StatusCode::kFailedPrecondition,
                       HasSubstr("extra parameter '1.weight' (#2)")));

  ParameterSet renamed;
  renamed.Extend("trunk", a.mlp.parameters());
  EXPECT_THAT(LoadCheckpoint(path, renamed),
              StatusIs(absl::StatusCode::kFailedPrecondition,
                       HasSubstr("#0 is '0.weight' in the checkpoint but 'trunk.0.weight' here")));

  // the parameters fit but the optimizer does not: still nothing is written
  Model same(5);
  const auto same_before = AllBits(same.mlp.parameters(), same.adam);
  EXPECT_THAT(
      LoadCheckpoint(path, same.mlp.parameters(), {{"actor", &same.adam}}),
      StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("optimizer 'actor' is not in")));
  Adam partial({same.mlp.parameters().vars()[0]}, AdamOptions());
  EXPECT_THAT(LoadCheckpoint(path, same.mlp.parameters(), {{"fm", &partial}}),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("state for 4 parameters")));
  EXPECT_EQ(AllBits(same.mlp.parameters(), same.adam), same_before);
}

TEST(CheckpointTest, CorruptedOrTruncatedFilesAreDataLoss) {
  Model a(1), b(2);
  const std::string path = TempPath("corrupt.ckpt");
  ASSERT_OK(SaveCheckpoint(path, a.mlp.parameters(), {{"fm", &a.adam}}));
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto before = AllBits(b.mlp.parameters(), b.adam);
  const auto write = [&](const std::string& contents) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << contents;
  };
  std::string flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x10;  // a bit inside the float data
  write(flipped);
  EXPECT_THAT(LoadCheckpoint(path, b.mlp.parameters(), {{"fm", &b.adam}}),
              StatusIs(absl::StatusCode::kDataLoss, HasSubstr("checksum")));
  write(bytes.substr(0, bytes.size() - 7));
  EXPECT_THAT(LoadCheckpoint(path, b.mlp.parameters()),
              StatusIs(absl::StatusCode::kDataLoss, HasSubstr(path)));
  write("not a checkpoint at all");
  EXPECT_THAT(LoadCheckpoint(path, b.mlp.parameters()),
              StatusIs(absl::StatusCode::kDataLoss, HasSubstr("holds no checkpoint")));
  EXPECT_EQ(AllBits(b.mlp.parameters(), b.adam), before);
}

TEST(CheckpointTest, IoFailuresAreErrnoStatuses) {
  Model a(1);
  EXPECT_THAT(SaveCheckpoint(TempPath("no/such/dir/x.ckpt"), a.mlp.parameters()),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("no/such/dir/x.ckpt")));
  EXPECT_THAT(LoadCheckpoint(TempPath("missing.ckpt"), a.mlp.parameters()),
              StatusIs(absl::StatusCode::kNotFound, HasSubstr("missing.ckpt")));
  // a full disk: /dev/full fails every write with ENOSPC
  const int fd = ::open("/dev/full", O_WRONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  EXPECT_THAT(::ctxrl::WriteAll(fd, std::string(1024, 'x'), "/dev/full"),
              StatusIs(absl::StatusCode::kResourceExhausted, HasSubstr("/dev/full")));
  ::close(fd);
  // an existing checkpoint survives a failed save over it (the rename never happens)
  const std::string dir = TempPath("readonly_target");
  ASSERT_EQ(::mkdir(dir.c_str(), 0755), 0);
  const std::string path = dir + "/x.ckpt/";  // a trailing slash: creating the temp fails
  EXPECT_FALSE(SaveCheckpoint(path, a.mlp.parameters()).ok());
}

TEST(CheckpointTest, DiskThatFillsDuringASaveKeepsThePreviousCheckpoint) {
  // RLIMIT_FSIZE makes write(2) fail part-way (EFBIG), the path a full disk (ENOSPC) takes;
  // SIGXFSZ is ignored so that the failure is an errno, not a signal
  Model a(1, {3, 256, 256, 2});  // ~270 KB of parameters and moments
  Train(a.mlp, a.adam, 2, 7);
  const std::string path = TempPath("filled.ckpt");
  ASSERT_OK(SaveCheckpoint(path, a.mlp.parameters(), {{"adam", &a.adam}}));
  const std::vector<std::vector<uint32_t>> saved = AllBits(a.mlp.parameters(), a.adam);
  Train(a.mlp, a.adam, 2, 8);  // the state the failed save would have written

  struct rlimit limit;
  ASSERT_EQ(::getrlimit(RLIMIT_FSIZE, &limit), 0);
  const struct rlimit unlimited = limit;
  limit.rlim_cur = 64 * 1024;
  auto old_handler = ::signal(SIGXFSZ, SIG_IGN);
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &limit), 0);
  const absl::Status status = SaveCheckpoint(path, a.mlp.parameters(), {{"adam", &a.adam}});
  ASSERT_EQ(::setrlimit(RLIMIT_FSIZE, &unlimited), 0);
  ::signal(SIGXFSZ, old_handler);

  EXPECT_FALSE(status.ok());
  EXPECT_THAT(std::string(status.message()), HasSubstr("filled.ckpt"));
  Model b(2, {3, 256, 256, 2});
  ASSERT_OK(LoadCheckpoint(path, b.mlp.parameters(), {{"adam", &b.adam}}));
  EXPECT_EQ(AllBits(b.mlp.parameters(), b.adam), saved);
}

TEST(CheckpointTest, DuplicateOptimizerNamesAreRejected) {
  Model a(1);
  EXPECT_THAT(
      SaveCheckpoint(TempPath("dup.ckpt"), a.mlp.parameters(), {{"q", &a.adam}, {"q", &a.adam}}),
      StatusIs(absl::StatusCode::kInvalidArgument, HasSubstr("'q'")));
}

TEST(CheckpointTest, StreamsCountersAndValuesRoundTripInMemory) {
  Model a(1), b(2);
  Rng stream(7, 1);
  for (int i = 0; i < 5; ++i) (void)stream.NextU64();
  int64_t updates = 42;
  std::vector<double> scales = {0.25, -1.5, 3.0};
  CheckpointContents saved;
  saved.parameters = &a.mlp.parameters();
  saved.optimizers = {{"adam", &a.adam}};
  saved.streams = {{"noise", &stream}};
  saved.counters = {{"updates", &updates}};
  saved.values = {{"scales", &scales}};
  ASSERT_OK_AND_ASSIGN(const std::string bytes, SerializeCheckpoint(saved));

  Rng restored_stream(0);
  int64_t restored_updates = 0;
  std::vector<double> restored_scales(3, 0.0);
  CheckpointContents into;
  into.parameters = &b.mlp.parameters();
  into.optimizers = {{"adam", &b.adam}};
  into.streams = {{"noise", &restored_stream}};
  into.counters = {{"updates", &restored_updates}};
  into.values = {{"scales", &restored_scales}};
  ASSERT_OK(RestoreCheckpoint(bytes, "memory", into));
  EXPECT_EQ(AllBits(b.mlp.parameters(), b.adam), AllBits(a.mlp.parameters(), a.adam));
  EXPECT_EQ(restored_stream.NextU64(), stream.NextU64());
  EXPECT_EQ(restored_updates, 42);
  EXPECT_EQ(restored_scales, scales);
}

TEST(CheckpointTest, AMissingStreamChangesNothingAndValuesTakeTheSavedLength) {
  Model a(1), b(2);
  std::vector<double> scales = {1.0, 2.0};
  CheckpointContents saved;
  saved.parameters = &a.mlp.parameters();
  saved.values = {{"scales", &scales}};
  ASSERT_OK_AND_ASSIGN(const std::string bytes, SerializeCheckpoint(saved));
  const auto before = AllBits(b.mlp.parameters(), b.adam);

  Rng stream(3);
  const uint64_t draw = Rng(3).NextU64();
  std::vector<double> none;
  CheckpointContents wants_stream;
  wants_stream.parameters = &b.mlp.parameters();
  wants_stream.values = {{"scales", &none}};
  wants_stream.streams = {{"noise", &stream}};
  EXPECT_THAT(RestoreCheckpoint(bytes, "memory", wants_stream),
              StatusIs(absl::StatusCode::kFailedPrecondition, HasSubstr("stream 'noise'")));
  EXPECT_EQ(AllBits(b.mlp.parameters(), b.adam), before);
  EXPECT_TRUE(none.empty());
  EXPECT_EQ(stream.NextU64(), draw);

  wants_stream.streams.clear();
  ASSERT_OK(RestoreCheckpoint(bytes, "memory", wants_stream));
  EXPECT_EQ(none, scales);
}

}  // namespace
}  // namespace ctxrl::nn
