#include "tensor/tensor.h"

#include <cstdint>

#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tensor/allocator.h"

namespace ctxrl::tensor {
namespace {

using ::testing::ElementsAre;

TEST(ShapeTest, CountsElementsAndPrints) {
  EXPECT_EQ(Shape({2, 3, 4}).num_elements(), 24);
  EXPECT_EQ(Shape().num_elements(), 1);
  EXPECT_EQ(Shape({240, 256}).ToString(), "[240, 256]");
  EXPECT_EQ(Shape({2, 3, 4}).WithDim(-1, 1), Shape({2, 3, 1}));
  EXPECT_EQ(Shape({2, 3, 4}).WithDim(1, -1), Shape({2, 4}));
}

TEST(ShapeTest, BroadcastsLikeNumpy) {
  bool ok = false;
  EXPECT_EQ(BroadcastShapes(Shape({240, 256}), Shape({256}), &ok), Shape({240, 256}));
  EXPECT_TRUE(ok);
  EXPECT_EQ(BroadcastShapes(Shape({3, 1, 5}), Shape({4, 1}), &ok), Shape({3, 4, 5}));
  EXPECT_TRUE(ok);
  BroadcastShapes(Shape({3, 2}), Shape({3}), &ok);
  EXPECT_FALSE(ok);
}

TEST(TensorTest, BuffersAre64ByteAligned) {
  for (int64_t n : {1, 7, 240 * 256, 100000}) {
    Tensor t = Tensor::Empty(Shape({n}));
    EXPECT_EQ(reinterpret_cast<uintptr_t>(t.data()) % 64, 0u) << n;
  }
}

TEST(TensorTest, CopiesAreShallowAndCloneIsDeep) {
  Tensor a = Tensor::Zeros({2, 3});
  Tensor b = a;
  Tensor c = a.Clone();
  b[4] = 5.0f;
  EXPECT_EQ(a[4], 5.0f);
  EXPECT_EQ(c[4], 0.0f);
  EXPECT_TRUE(a.SharesBufferWith(b));
  EXPECT_FALSE(a.SharesBufferWith(c));
}

TEST(TensorTest, RowsAndReshapeAreViews) {
  Tensor a = Tensor::FromVector({3, 2}, std::vector<float>{0, 1, 2, 3, 4, 5});
  Tensor middle = a.Rows(1, 1);
  EXPECT_EQ(middle.shape(), Shape({1, 2}));
  EXPECT_THAT(middle.ToVector(), ElementsAre(2, 3));
  middle[0] = 20.0f;
  EXPECT_EQ(a.at(1, 0), 20.0f);
  Tensor flat = a.Reshape({6});
  EXPECT_EQ(flat[2], 20.0f);
  EXPECT_EQ(a.matrix().rows(), 3);
  EXPECT_EQ(a.matrix()(2, 1), 5.0f);
}

TEST(TensorTest, CastsBetweenPrecisions) {
  Tensor a = Tensor::FromVector({2}, std::vector<float>{0.5f, -1.25f});
  DTensor d = a.Cast<double>();
  EXPECT_THAT(d.ToVector(), ElementsAre(0.5, -1.25));
}

TEST(TensorDeathTest, BadViewsNameTheShape) {
  Tensor a = Tensor::Zeros({3, 2});
  EXPECT_DEATH(a.Reshape({4}), "Reshape \\[3, 2\\] to \\[4\\]");
  EXPECT_DEATH(a.Rows(2, 2), "Rows\\(2, 2\\) of shape \\[3, 2\\]");
  EXPECT_DEATH(a.item(), "item\\(\\) of a tensor of shape \\[3, 2\\]");
}

#if !defined(__SANITIZE_ADDRESS__)
TEST(AllocatorTest, ReusesFreedBuffersOfTheSameSize) {
  { Tensor warm = Tensor::Empty({240, 256}); }
  const AllocatorStats before = GetAllocatorStats();
  for (int i = 0; i < 10; ++i) {
    Tensor t = Tensor::Empty({240, 256});
    (void)t;
  }
  const AllocatorStats after = GetAllocatorStats();
  EXPECT_EQ(after.system_allocations, before.system_allocations);
  EXPECT_GE(after.cache_hits - before.cache_hits, 10);
}
#endif

TEST(AllocatorTest, BlocksOfAHugePageOrMoreStartOnOne) {
  constexpr uintptr_t kHugePage = uintptr_t{2} << 20;
  for (size_t bytes : {kHugePage, kHugePage + 1, size_t{16005120}}) {  // the last: [240, 16672]
    void* p = AllocateBuffer(bytes);
    EXPECT_EQ(reinterpret_cast<uintptr_t>(p) % kHugePage, 0u) << bytes << " bytes";
    static_cast<char*>(p)[bytes - 1] = 1;  // all of it is usable
    FreeBuffer(p, bytes);
  }
  void* small = AllocateBuffer(1000);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(small) % kTensorAlignment, 0u);
  FreeBuffer(small, 1000);
}

}  // namespace
}  // namespace ctxrl::tensor
