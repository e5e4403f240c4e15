#include "tensor/gemm.h"

#include <array>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>
#include <vector>

#include "Eigen/Core"
#include "base/rng.h"
#include "gtest/gtest.h"
#include "tensor/random.h"

namespace ctxrl::tensor {
namespace {

// reference product by the definition, element by element
DTensor NaiveProduct(const DTensor& a, bool ta, const DTensor& b, bool tb) {
  const int64_t m = ta ? a.dim(1) : a.dim(0), k = ta ? a.dim(0) : a.dim(1);
  const int64_t n = tb ? b.dim(0) : b.dim(1);
  DTensor out = DTensor::Zeros({m, n});
  for (int64_t i = 0; i < m; ++i)
    for (int64_t j = 0; j < n; ++j)
      for (int64_t p = 0; p < k; ++p)
        out.at(i, j) += (ta ? a.at(p, i) : a.at(i, p)) * (tb ? b.at(j, p) : b.at(p, j));
  return out;
}

// random operands of an m·k·n product with the given transposes, a random C, and op(a)·op(b)
struct ProductCase {
  DTensor a, b, c, expected;
};
ProductCase RandomProduct(int64_t m, int64_t k, int64_t n, bool ta, bool tb, Rng& rng) {
  ProductCase p;
  p.a = RandomNormal<double>(ta ? Shape({k, m}) : Shape({m, k}), rng);
  p.b = RandomNormal<double>(tb ? Shape({n, k}) : Shape({k, n}), rng);
  p.c = RandomNormal<double>({m, n}, rng);
  p.expected = NaiveProduct(p.a, ta, p.b, tb);
  return p;
}

TEST(GemmTest, MatchesDefinitionForAllTransposes) {
  Rng rng(1);
  for (bool ta : {false, true}) {
    for (bool tb : {false, true}) {
      DTensor a = RandomNormal<double>(ta ? Shape({5, 3}) : Shape({3, 5}), rng);
      DTensor b = RandomNormal<double>(tb ? Shape({4, 5}) : Shape({5, 4}), rng);
      DTensor c = RandomNormal<double>({3, 4}, rng);
      DTensor expected = NaiveProduct(a, ta, b, tb);
      DTensor out = c.Clone();
      Gemm(a, ta, b, tb, 2.0, 0.5, out);
      for (int64_t i = 0; i < out.size(); ++i) {
        EXPECT_NEAR(out[i], 2.0 * expected[i] + 0.5 * c[i], 1e-12) << ta << tb;
      }
    }
  }
}

TEST(GemmTest, BlockedShapesMatchDefinitionForAllTransposes) {
  // wide enough for Eigen's kernels (n >= 16 floats / 8 doubles), k beyond one packing block,
  // m and n not multiples of the register tiles; and one narrow result
  Rng rng(2);
  for (const std::array<int64_t, 3>& mkn : {std::array<int64_t, 3>{37, 700, 33},
                                            std::array<int64_t, 3>{250, 40, 70},
                                            std::array<int64_t, 3>{9, 300, 12}}) {
    const int64_t m = mkn[0], k = mkn[1], n = mkn[2];
    for (bool ta : {false, true}) {
      for (bool tb : {false, true}) {
        const ProductCase p = RandomProduct(m, k, n, ta, tb, rng);
        DTensor out = p.c.Clone();
        Gemm(p.a, ta, p.b, tb, 1.5, 1.0, out);
        Tensor out_f = Tensor::Empty({m, n});
        Gemm(p.a.Cast<float>(), ta, p.b.Cast<float>(), tb, 1.0f, 0.0f, out_f);
        for (int64_t i = 0; i < out.size(); ++i) {
          ASSERT_NEAR(out[i], 1.5 * p.expected[i] + p.c[i], 1e-10) << m << "x" << k << "x" << n;
          // float sums of k products of unit normals: error ~ sqrt(k) ulp of the terms
          ASSERT_NEAR(out_f[i], p.expected[i], 1e-4 * std::sqrt(static_cast<double>(k)))
              << m << "x" << k << "x" << n << " ta " << ta << " tb " << tb;
        }
      }
    }
  }
}

TEST(GemmTest, SplitAcrossThreadsMatchesDefinitionAndCountsFlopsOnce) {
  SetGemmThreads(2);
  ASSERT_EQ(GemmThreads(), 2);
  Rng rng(7);
  // split by rows and (n >= 4m) by columns, with partial last blocks
  for (const std::array<int64_t, 3>& mkn :
       {std::array<int64_t, 3>{251, 130, 96}, std::array<int64_t, 3>{300, 64, 12},
        std::array<int64_t, 3>{60, 130, 251}, std::array<int64_t, 3>{10, 3000, 40}}) {
    const int64_t m = mkn[0], k = mkn[1], n = mkn[2];
    for (bool ta : {false, true}) {
      for (bool tb : {false, true}) {
        const ProductCase p = RandomProduct(m, k, n, ta, tb, rng);
        DTensor out = p.c.Clone();
        const int64_t before = GemmFlopsOnThisThread();
        Gemm(p.a, ta, p.b, tb, 2.0, 0.5, out);
        EXPECT_EQ(GemmFlopsOnThisThread() - before, 2 * m * n * k);
        for (int64_t i = 0; i < out.size(); ++i) {
          ASSERT_NEAR(out[i], 2.0 * p.expected[i] + 0.5 * p.c[i], 1e-10)
              << m << "x" << k << "x" << n << " ta " << ta << " tb " << tb << " at " << i;
        }
      }
    }
  }
  // products from two threads at once: one borrows the team, the other runs alone
  const Tensor a = RandomNormal<float>({240, 256}, rng), b = RandomNormal<float>({256, 256}, rng);
  SetGemmThreads(1);
  const Tensor reference = MatMul(a, b);
  SetGemmThreads(2);
  const Tensor split = MatMul(a, b);
  std::vector<Tensor> results(2);
  std::thread other([&] {
    for (int i = 0; i < 50; ++i) results[1] = MatMul(a, b);
  });
  for (int i = 0; i < 50; ++i) results[0] = MatMul(a, b);
  other.join();
  // a split product gives the bits of the whole one, whoever got the team
  for (const Tensor& r : results) EXPECT_EQ(r.ToVector(), reference.ToVector());
  EXPECT_EQ(split.ToVector(), reference.ToVector());
  // so does one split by columns (much wider than tall), at widths that leave edge tiles
  for (const int64_t n : {2048, 2000, 1234}) {
    const Tensor h = RandomNormal<float>({240, 64}, rng), wide = RandomNormal<float>({64, n}, rng);
    const DTensor hd = RandomNormal<double>({100, 64}, rng),
                  wd = RandomNormal<double>({64, n}, rng);
    const Tensor two_f = MatMul(h, wide), two_t = MatMul(wide, h, true, true);
    const DTensor two_d = MatMul(hd, wd);
    SetGemmThreads(1);
    EXPECT_EQ(two_f.ToVector(), MatMul(h, wide).ToVector()) << n;
    EXPECT_EQ(two_t.ToVector(), MatMul(wide, h, true, true).ToVector()) << n;
    EXPECT_EQ(two_d.ToVector(), MatMul(hd, wd).ToVector()) << n;
    SetGemmThreads(2);
  }
  // batched products share out their entries (per-sample GEMVs and small GEMMs), the same
  // products as on one thread
  const Tensor w = RandomNormal<float>({240, 32, 256}, rng),
               h = RandomNormal<float>({240, 256, 1}, rng);
  const Tensor shared = RandomNormal<float>({256, 20}, rng);
  const int64_t before = GemmFlopsOnThisThread();
  const Tensor gemv_split = BatchedMatMul(w, h), gemm_split = BatchedMatMul(w, shared);
  EXPECT_EQ(GemmFlopsOnThisThread() - before, 2 * 240 * 32 * 256 * (1 + 20));
  SetGemmThreads(1);
  EXPECT_EQ(BatchedMatMul(w, h).ToVector(), gemv_split.ToVector());
  EXPECT_EQ(BatchedMatMul(w, shared).ToVector(), gemm_split.ToVector());
}

TEST(GemmTest, ParallelPartsRunOnceEachAndCountTheirFlopsOnTheCaller) {
  Rng rng(8);
  const Tensor a = RandomNormal<float>({16, 8}, rng), b = RandomNormal<float>({8, 4}, rng);
  const Tensor reference = MatMul(a, b);
  for (const int threads : {1, 2}) {
    SetGemmThreads(threads);
    std::vector<int> calls(2, 0);
    std::vector<Tensor> products(2);
    int seen_parts = 0;
    const int64_t before = GemmFlopsOnThisThread();
    ParallelOnGemmThreads([&](int part, int parts) {
      ++calls[static_cast<size_t>(part)];
      if (part == 0) seen_parts = parts;
      products[static_cast<size_t>(part)] = MatMul(a, b);
    });
    EXPECT_EQ(seen_parts, threads);
    EXPECT_EQ(calls[0], 1);
    EXPECT_EQ(calls[1], threads == 2 ? 1 : 0);
    EXPECT_EQ(GemmFlopsOnThisThread() - before, threads * 2 * 16 * 8 * 4);
    for (int p = 0; p < threads; ++p) {
      EXPECT_EQ(products[static_cast<size_t>(p)].ToVector(), reference.ToVector());
    }
  }
  SetGemmThreads(1);
}

TEST(GemmTest, APartThatHasEndedTakesHalfOfTheOtherPartsLargeProducts) {
  Rng rng(9);
  const Tensor a = RandomNormal<float>({240, 256}, rng), b = RandomNormal<float>({256, 256}, rng);
  const Tensor h = RandomNormal<float>({240, 64}, rng), wide = RandomNormal<float>({64, 2048}, rng);
  const Tensor w = RandomNormal<float>({240, 32, 256}, rng),
               x = RandomNormal<float>({240, 256, 1}, rng);
  SetGemmThreads(1);
  const Tensor rows = MatMul(a, b), columns = MatMul(h, wide), batched = BatchedMatMul(w, x);
  SetGemmThreads(2);
  std::vector<Tensor> products;
  int64_t relayed = 0, flops = 0;
  ParallelOnGemmThreads([&](int part, int parts) {
    ASSERT_EQ(parts, 2);
    if (part == 1) return;  // ends at once; its thread then serves part 0
    // the relay starts serving just after part 1 returns
    const int64_t start = GemmProductsRelayed();
    for (int i = 0; i < 100000 && GemmProductsRelayed() == start; ++i) MatMul(a, b);
    relayed = GemmProductsRelayed();
    flops = GemmFlopsOnThisThread();
    products = {MatMul(a, b), MatMul(h, wide), BatchedMatMul(w, x)};
    relayed = GemmProductsRelayed() - relayed;
    flops = GemmFlopsOnThisThread() - flops;
  });
  SetGemmThreads(1);
  EXPECT_EQ(relayed, 3);  // split by rows, by columns, and a batch by entries
  ASSERT_EQ(products.size(), 3u);
  EXPECT_EQ(products[0].ToVector(), rows.ToVector());
  EXPECT_EQ(products[1].ToVector(), columns.ToVector());
  EXPECT_EQ(products[2].ToVector(), batched.ToVector());
  // each counted once, on the part that issued it
  EXPECT_EQ(flops, 2 * 240 * 256 * 256 + 2 * 240 * 64 * 2048 + 2 * 240 * 32 * 256);
}

TEST(GemmTest, CountsFlopsOfEveryProduct) {
  Rng rng(3);
  const Tensor a = RandomNormal<float>({6, 5}, rng), b = RandomNormal<float>({5, 40}, rng);
  const int64_t before = GemmFlopsOnThisThread();
  MatMul(a, b);
  BatchedMatMul(RandomNormal<float>({3, 6, 5}, rng), b);
  EXPECT_EQ(GemmFlopsOnThisThread() - before, 2 * 6 * 5 * 40 * (1 + 3));
}

TEST(GemmTest, VectorAndFewRowShapesMatchDefinitionForAllTransposes) {
  // n = 1 and m = 1 (GEMV) and k = 1 (outer product, GER); m = 2 and 3 go row by row (but not
  // with B read transposed and k < 128), m = 4 and a product of 4 MFLOP or more do not: every
  // side of those boundaries, with beta 0, 1 and 0.5
  Rng rng(4);
  for (const auto& [m, k, n] :
       {std::array<int64_t, 3>{3, 5, 1}, {1, 5, 4}, {3, 1, 4}, {1, 5, 1}, {1, 1, 4}, {3, 1, 1},
        {2, 32, 256}, {3, 256, 32}, {2, 200, 7}, {3, 40, 9}, {4, 256, 32}, {2, 2048, 1024}}) {
    for (bool ta : {false, true}) {
      for (bool tb : {false, true}) {
        for (double beta : {0.0, 1.0, 0.5}) {
          DTensor a = RandomNormal<double>(ta ? Shape({k, m}) : Shape({m, k}), rng);
          DTensor b = RandomNormal<double>(tb ? Shape({n, k}) : Shape({k, n}), rng);
          DTensor c = RandomNormal<double>({m, n}, rng);
          DTensor expected = NaiveProduct(a, ta, b, tb);
          DTensor out = c.Clone();
          if (beta == 0.0) out.Fill(std::numeric_limits<double>::quiet_NaN());
          Gemm(a, ta, b, tb, 2.0, beta, out);
          for (int64_t i = 0; i < out.size(); ++i) {
            ASSERT_NEAR(out[i], 2.0 * expected[i] + (beta == 0.0 ? 0.0 : beta * c[i]),
                        1e-12 * static_cast<double>(k + 1))
                << m << "x" << k << "x" << n << " ta " << ta << " tb " << tb << " beta " << beta;
          }
        }
      }
    }
  }
}

TEST(GemmTest, BetaZeroIgnoresGarbageInOutput) {
  Rng rng(2);
  Tensor a = RandomNormal<float>({4, 6}, rng), b = RandomNormal<float>({6, 2}, rng);
  Tensor out = Tensor::Full({4, 2}, std::numeric_limits<float>::quiet_NaN());
  Gemm(a, false, b, false, 1.0f, 0.0f, out);
  for (int64_t i = 0; i < out.size(); ++i) EXPECT_TRUE(std::isfinite(out[i]));
}

TEST(GemmTest, BatchedMatchesPerEntryProductsAndSharedOperand) {
  Rng rng(3);
  DTensor a = RandomNormal<double>({7, 3, 5}, rng);
  DTensor b = RandomNormal<double>({7, 5, 1}, rng);  // per-sample matrix-vector products
  DTensor shared = RandomNormal<double>({5, 2}, rng);
  DTensor out = BatchedMatMul(a, b);
  DTensor out_shared = BatchedMatMul(a, shared);
  for (int64_t i = 0; i < 7; ++i) {
    DTensor ai = a.Rows(i, 1).Reshape({3, 5});
    DTensor e = NaiveProduct(ai, false, b.Rows(i, 1).Reshape({5, 1}), false);
    DTensor es = NaiveProduct(ai, false, shared, false);
    for (int64_t j = 0; j < 3; ++j) {
      EXPECT_NEAR(out.data()[i * 3 + j], e[j], 1e-12);
      for (int64_t c = 0; c < 2; ++c) {
        EXPECT_NEAR(out_shared.data()[(i * 3 + j) * 2 + c], es.at(j, c), 1e-12);
      }
    }
  }
  // transposed batched operands
  DTensor at = RandomNormal<double>({2, 5, 3}, rng), bt = RandomNormal<double>({2, 4, 5}, rng);
  DTensor o = BatchedMatMul(at, bt, true, true);
  EXPECT_EQ(o.shape(), Shape({2, 3, 4}));
  DTensor e1 =
      NaiveProduct(at.Rows(1, 1).Reshape({5, 3}), true, bt.Rows(1, 1).Reshape({4, 5}), true);
  for (int64_t j = 0; j < 12; ++j) EXPECT_NEAR(o.data()[12 + j], e1[j], 1e-12);
}

// The caches of x86-64 CPUs with AVX-512 (L1, L2, L3 bytes as Eigen queries them): a Skylake-SP
// Xeon, a Zen 5 EPYC, a Sapphire Rapids Xeon, and a small made-up one.
constexpr std::array<std::array<std::ptrdiff_t, 3>, 4> kCacheConfigs = {{
    {32 << 10, 1 << 20, 32 << 20},
    {48 << 10, 1 << 20, 512 << 20},
    {48 << 10, 2 << 20, 105 << 20},
    {16 << 10, 256 << 10, 4 << 20},
}};

// The product of every configuration, as bytes; `product` computes one.
template <typename Product>
std::vector<std::vector<char>> UnderEachCacheConfig(Product product) {
  std::ptrdiff_t l1, l2, l3;
  Eigen::internal::manage_caching_sizes(Eigen::GetAction, &l1, &l2, &l3);
  std::vector<std::vector<char>> results;
  for (const auto& [c1, c2, c3] : kCacheConfigs) {
    Eigen::setCpuCacheSizes(c1, c2, c3);
    const Tensor out = product();
    const char* bytes = reinterpret_cast<const char*>(out.data());
    results.emplace_back(bytes, bytes + out.size() * sizeof(float));
  }
  Eigen::setCpuCacheSizes(l1, l2, l3);
  return results;
}

TEST(GemmTest, SameBitsWhateverCachesTheCpuReports) {
  Rng rng(5);
  // depths below and beyond one pass, products big enough to be blocked in m and n, and the
  // narrow and vector shapes
  for (const auto& [m, k, n] : {std::array<int64_t, 3>{240, 2000, 256}, {1000, 700, 64},
                                 {240, 5760, 32}, {64, 1500, 12}, {300, 900, 1}, {1, 900, 300},
                                 {240, 1, 256}}) {
    for (bool ta : {false, true}) {
      for (bool tb : {false, true}) {
        const Tensor a = RandomNormal<float>(ta ? Shape({k, m}) : Shape({m, k}), rng);
        const Tensor b = RandomNormal<float>(tb ? Shape({n, k}) : Shape({k, n}), rng);
        const auto results = UnderEachCacheConfig([&] { return MatMul(a, b, ta, tb); });
        for (size_t i = 1; i < results.size(); ++i) {
          EXPECT_TRUE(results[i] == results[0])
              << m << "x" << k << "x" << n << " ta " << ta << " tb " << tb << ": cache config "
              << i << " gives other bits than config 0";
        }
      }
    }
  }
}

TEST(GemmTest, CacheConfigsDoChangeEigensOwnProduct) {
  // the test above could not fail if the configurations did not change Eigen's blocking: its
  // own product rounds differently under them
  Rng rng(6);
  const Tensor a = RandomNormal<float>({240, 2000}, rng), b = RandomNormal<float>({2000, 256}, rng);
  using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  const auto results = UnderEachCacheConfig([&] {
    Tensor out = Tensor::Empty({240, 256});
    Eigen::Map<RowMajor>(out.data(), 240, 256).noalias() =
        Eigen::Map<const RowMajor>(a.data(), 240, 2000) *
        Eigen::Map<const RowMajor>(b.data(), 2000, 256);
    return out;
  });
  EXPECT_FALSE(results[0] == results[1]);
}

// out = x·wᵀ + bias the plain way: bias in every row, then the product added
template <typename T>
BasicTensor<T> FillThenGemm(const BasicTensor<T>& x, const BasicTensor<T>& w,
                            const BasicTensor<T>& bias) {
  BasicTensor<T> out = BasicTensor<T>::Empty({x.dim(0), w.dim(0)});
  for (int64_t r = 0; r < out.dim(0); ++r) {
    std::memcpy(out.data() + r * out.dim(1), bias.data(),
                static_cast<size_t>(out.dim(1)) * sizeof(T));
  }
  Gemm(x, false, w, true, T(1), T(1), out);
  return out;
}

TEST(GemmTest, AffineInColumnBlocksGivesTheBitsOfFillThenGemmAtAnyThreadCount) {
  Rng rng(11);
  // narrow (one block), a hypernetwork's output layers at acting, evaluation and replay-batch
  // rows, widths leaving edge tiles, few rows (the unblocked path), and a one-input layer (an
  // outer product: ODE's actor on its scalar state)
  for (const std::array<int64_t, 3>& mkn :
       {std::array<int64_t, 3>{240, 256, 256}, std::array<int64_t, 3>{240, 1, 256},
        std::array<int64_t, 3>{200, 1, 8192}, std::array<int64_t, 3>{20, 64, 8192},
        std::array<int64_t, 3>{200, 64, 8192}, std::array<int64_t, 3>{240, 64, 16672},
        std::array<int64_t, 3>{240, 64, 1234}, std::array<int64_t, 3>{37, 50, 5003},
        std::array<int64_t, 3>{5, 64, 8192}}) {
    const int64_t m = mkn[0], k = mkn[1], n = mkn[2];
    const Tensor x = RandomNormal<float>({m, k}, rng), w = RandomNormal<float>({n, k}, rng);
    const Tensor bias = RandomNormal<float>({n}, rng);
    const std::vector<float> reference = FillThenGemm(x, w, bias).ToVector();
    for (int threads : {1, 2}) {
      SetGemmThreads(threads);
      Tensor out = Tensor::Empty({m, n});
      const int64_t before = GemmFlopsOnThisThread();
      Affine(x, w, bias, out);
      EXPECT_EQ(GemmFlopsOnThisThread() - before, 2 * m * n * k);
      EXPECT_EQ(out.ToVector(), reference) << m << "x" << k << "x" << n << " on " << threads;
      // inside a parallel part, where the other part may take half of the blocks
      std::vector<Tensor> parts = {Tensor::Zeros({m, n}), Tensor::Zeros({m, n})};
      ParallelOnGemmThreads([&](int part, int) {
        Affine(x, w, bias, parts[static_cast<size_t>(part)]);
      });
      for (int part = 0; part < threads; ++part) {
        EXPECT_EQ(parts[static_cast<size_t>(part)].ToVector(), reference)
            << m << "x" << k << "x" << n << " in part " << part;
      }
    }
    SetGemmThreads(1);
  }
  // and the definition, in doubles
  const DTensor x = RandomNormal<double>({30, 20}, rng), w = RandomNormal<double>({4000, 20}, rng);
  const DTensor bias = RandomNormal<double>({4000}, rng);
  DTensor out = DTensor::Empty({30, 4000});
  Affine(x, w, bias, out);
  const DTensor product = NaiveProduct(x, false, w, true);
  for (int64_t r = 0; r < 30; ++r) {
    for (int64_t c = 0; c < 4000; ++c) {
      ASSERT_NEAR(out.at(r, c), product.at(r, c) + bias[c], 1e-10) << r << ", " << c;
    }
  }
}

TEST(GemmDeathTest, MismatchNamesBothShapes) {
  Tensor a = Tensor::Zeros({2, 3}), b = Tensor::Zeros({4, 5});
  EXPECT_DEATH(MatMul(a, b), "inner dimensions differ: a \\[2, 3\\] b \\[4, 5\\]");
  Tensor x = Tensor::Zeros({3, 2, 3}), y = Tensor::Zeros({4, 3, 1});
  EXPECT_DEATH(BatchedMatMul(x, y), "batch sizes differ: a \\[3, 2, 3\\] b \\[4, 3, 1\\]");
  Tensor out = Tensor::Zeros({2, 4}), bias = Tensor::Zeros({5});
  EXPECT_DEATH(Affine(a, Tensor::Zeros({4, 3}), bias, out),
               "Affine output \\[2, 4\\] bias \\[5\\] for x \\[2, 3\\] w \\[4, 3\\]");
}

}  // namespace
}  // namespace ctxrl::tensor
