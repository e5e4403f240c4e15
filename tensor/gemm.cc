#include "tensor/gemm.h"

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <vector>

#include "Eigen/Core"
#include "base/check.h"
#include "tensor/spin_team.h"

namespace ctxrl::tensor {
namespace {

inline void SpinPause() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

template <typename T>
using MatrixMap = Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>;

template <typename T>
using Vector = Eigen::Matrix<T, Eigen::Dynamic, 1>;
template <typename T>
using StridedRowMajor =
    Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>, 0,
               Eigen::OuterStride<>>;

// Eigen sizes the depth kc of one pass over the operands from the L1 size it queries from the
// CPU, and a different kc sums each result element in a different order: the same product then
// rounds differently on a CPU with another L1 (docs/architecture.md, "Numerics"). The depth is
// therefore sized here for a fixed L1 of 32 KiB, the smallest of the x86-64 CPUs with AVX-512;
// the row and column blocks still follow the real caches, since they change only the speed.
template <typename T>
Eigen::Index DepthBlock(Eigen::Index k) {
  using Traits = Eigen::internal::gebp_traits<T, T>;
  constexpr Eigen::Index kL1Bytes = 32 * 1024;
#ifdef EIGEN_VECTORIZE_AVX512
  constexpr Eigen::Index kL1Budget = 4 * kL1Bytes;  // Eigen's own allowance for AVX-512 panels
#else
  constexpr Eigen::Index kL1Budget = kL1Bytes;
#endif
  constexpr Eigen::Index kPeel = 8;  // Eigen's kernel unrolls the depth by 8
  // an mr × kc panel of A, a kc × nr panel of B and the mr × nr result tile fit the budget
  constexpr Eigen::Index kTile = Traits::mr * Traits::nr * sizeof(T);
  constexpr Eigen::Index kPerDepth = (Traits::mr + Traits::nr) * sizeof(T);
  constexpr Eigen::Index kMaxDepth = std::max<Eigen::Index>(
      ((kL1Budget - kTile) / kPerDepth) & ~(kPeel - 1), kPeel);
  if (k <= kMaxDepth) return k;
  // as many passes as kMaxDepth needs, their depths as even as the peeling allows
  const Eigen::Index passes = (k + kMaxDepth - 1) / kMaxDepth;
  return ((k + passes - 1) / passes + kPeel - 1) / kPeel * kPeel;
}

// Eigen's GEMM packs both operands into scratch blocks that it allocates and frees on every
// call. At the update's shapes (240×256×256: ~0.5 MB) glibc serves those from fresh pages
// (mmap, or sbrk after a trim), so the product ran page-fault bound at ~35 GFLOP/s instead of
// ~150. Handing Eigen a per-thread packing arena that only ever grows removes that: the same
// kernels then beat OpenBLAS's sgemm by 1.3-1.45× (docs/benchmarks_log.md).
template <typename T>
class PackingBlocking : public Eigen::internal::level3_blocking<T, T> {
 public:
  // blocking for a row-major [m, n] result, which Eigen computes as the column-major [n, m]
  // transposed product: its "rows" are our n and its "cols" our m
  PackingBlocking(Eigen::Index m, Eigen::Index n, Eigen::Index k) {
    this->m_mc = n;
    this->m_nc = m;
    this->m_kc = k;
    Eigen::internal::computeProductBlockingSizes<T, T, 1>(this->m_kc, this->m_mc, this->m_nc,
                                                         Eigen::Index(1));
    this->m_kc = DepthBlock<T>(k);
    const size_t size_a = RoundUp(static_cast<size_t>(this->m_kc * this->m_mc));
    const size_t size_b = RoundUp(static_cast<size_t>(this->m_kc * this->m_nc));
    T* arena = Arena(size_a + size_b);
    this->m_blockA = arena;
    this->m_blockB = arena + size_a;
  }

 private:
  static constexpr size_t kAlign = 64;  // one cache line, the widest vector load
  static size_t RoundUp(size_t n) {
    constexpr size_t per_line = kAlign / sizeof(T);
    return (n + per_line - 1) / per_line * per_line;
  }
  struct FreeDeleter {
    void operator()(T* p) const { std::free(p); }
  };
  // this thread's arena of at least `size` elements (grown, never shrunk)
  static T* Arena(size_t size) {
    thread_local std::unique_ptr<T, FreeDeleter> arena;
    thread_local size_t capacity = 0;
    if (size > capacity) {
      arena.reset(static_cast<T*>(std::aligned_alloc(kAlign, RoundUp(size) * sizeof(T))));
      CTXRL_CHECK(arena != nullptr) << "GEMM packing arena of " << size << " elements";
      capacity = size;
    }
    return arena.get();
  }
};

// C += alpha·op(A)·op(B) on row-major pointers with Eigen's blocked kernel
template <typename T, int kLhsOrder, int kRhsOrder>
void EigenGemmAccumulate(const T* a, Eigen::Index lda, const T* b, Eigen::Index ldb, T alpha,
                         T* out, Eigen::Index ldc, Eigen::Index m, Eigen::Index n,
                         Eigen::Index k) {
  PackingBlocking<T> blocking(m, n, k);
  Eigen::internal::general_matrix_matrix_product<Eigen::Index, T, kLhsOrder, false, T, kRhsOrder,
                                                 false, Eigen::RowMajor, 1>::run(
      m, n, k, a, lda, b, ldb, out, 1, ldc, alpha, blocking, nullptr);
}

template <typename T>
void EigenGemm(const T* a, int64_t lda, bool ta, const T* b, int64_t ldb, bool tb, T alpha, T beta,
               T* out, int64_t ldc, int64_t m, int64_t n, int64_t k) {
  Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>, 0,
             Eigen::OuterStride<>>
      C(out, m, n, Eigen::OuterStride<>(ldc));
  if (beta == T(0)) {
    C.setZero();
  } else if (beta != T(1)) {
    C *= beta;
  }
  // a row-major matrix read transposed is a column-major one with the same leading dimension
  constexpr int kRow = Eigen::RowMajor, kCol = Eigen::ColMajor;
  if (!ta && !tb) EigenGemmAccumulate<T, kRow, kRow>(a, lda, b, ldb, alpha, out, ldc, m, n, k);
  if (!ta && tb) EigenGemmAccumulate<T, kRow, kCol>(a, lda, b, ldb, alpha, out, ldc, m, n, k);
  if (ta && !tb) EigenGemmAccumulate<T, kCol, kRow>(a, lda, b, ldb, alpha, out, ldc, m, n, k);
  if (ta && tb) EigenGemmAccumulate<T, kCol, kCol>(a, lda, b, ldb, alpha, out, ldc, m, n, k);
}

// C = alpha·op(A)·op(B) + beta·C when one of m, n, k is 1, C row-major and contiguous
template <typename T>
void VectorProduct(const T* a, int64_t a_rows, int64_t a_cols, bool ta, const T* b,
                   int64_t b_rows, int64_t b_cols, bool tb, T alpha, T beta, T* out, int64_t m,
                   int64_t n, int64_t k) {
  MatrixMap<T> C(out, m, n);
  if (beta == T(0)) {  // beta = 0 ignores out's old values (NaNs included), as for GEMM
    C.setZero();
  } else if (beta != T(1)) {
    C *= beta;
  }
  const StridedRowMajor<T> A(a, a_rows, a_cols, Eigen::OuterStride<>(a_cols));
  const StridedRowMajor<T> B(b, b_rows, b_cols, Eigen::OuterStride<>(b_cols));
  if (n == 1) {  // out = op(A)·x
    const Eigen::Map<const Vector<T>> x(b, k);
    Eigen::Map<Vector<T>> y(out, m);
    if (ta) y.noalias() += alpha * A.transpose() * x; else y.noalias() += alpha * A * x;
  } else if (m == 1) {  // outᵀ = op(B)ᵀ·x
    const Eigen::Map<const Vector<T>> x(a, k);
    Eigen::Map<Vector<T>> y(out, n);
    if (tb) y.noalias() += alpha * B * x; else y.noalias() += alpha * B.transpose() * x;
  } else {  // k = 1: out = x·yᵀ
    const Eigen::Map<const Vector<T>> x(a, m), y(b, n);
    C.noalias() += (alpha * x) * y.transpose();
  }
}

// C = alpha·op(A)·op(B) + beta·C one row at a time, each row a vector-matrix product: for a few
// rows against a large op(B) (the rows of the networks that share one sample's adapter weights),
// GEMM would pack all of op(B) for every product; row by row it is read from cache instead.
template <typename T>
void RowByRow(const T* a, int64_t a_rows, int64_t a_cols, bool ta, const T* b, int64_t b_rows,
              int64_t b_cols, bool tb, T alpha, T beta, T* out, int64_t m, int64_t n, int64_t k) {
  thread_local std::vector<T> column;  // a row of op(A) when A is read transposed
  for (int64_t r = 0; r < m; ++r) {
    const T* row = a + r * a_cols;
    if (ta) {
      column.resize(static_cast<size_t>(k));
      for (int64_t i = 0; i < k; ++i) column[static_cast<size_t>(i)] = a[i * a_cols + r];
      row = column.data();
    }
    VectorProduct(row, 1, k, false, b, b_rows, b_cols, tb, alpha, beta, out + r * n, 1, n, k);
  }
}
// When a product goes RowByRow (tensor/gemm_benchmark's BM_BatchedGemmSharedRows): up to 3
// rows, unless each output is a dot product of short rows of B (read transposed, k < 128), which
// GEMM's packed kernel does better.
bool GoesRowByRow(int64_t m, int64_t k, bool tb) { return m <= 3 && !(tb && k < 128); }

// Split products give the bits of the whole one only if each part's blocks start where the
// whole product's register tiles do: Eigen runs the tiles at the edges with other kernels,
// which round differently. Row blocks are multiples of 8 (Eigen's nr = 4 along our m, two
// tiles); column blocks of Eigen's mr along our n (48 floats with AVX-512: three 64-byte
// lines, so no line is shared between threads either).
constexpr int64_t kRowQuantum = 8;
template <typename T>
constexpr int64_t kColumnQuantum = Eigen::internal::gebp_traits<T, T>::mr;
static_assert(kRowQuantum % Eigen::internal::gebp_traits<float, float>::nr == 0 &&
                  kRowQuantum % Eigen::internal::gebp_traits<double, double>::nr == 0,
              "row blocks must hold whole register tiles");
// Below this many FLOPs a product is not split: the hand-off would cost more than it saves.
constexpr int64_t kMinSplitFlops = int64_t{4} << 20;
// The same for a batch of products: per-sample GEMVs are memory-bound, and two cores stream
// more than one, so smaller batches pay (a 240 x [32, 256] x [256, 1] adapter product: 3.9 MFLOP)
constexpr int64_t kMinBatchSplitFlops = int64_t{1} << 20;

// The process's GEMM threads (SetGemmThreads), shared by whichever thread multiplies first.
struct GemmTeam {
  explicit GemmTeam(int threads) : team(threads) {}
  SpinTeam team;
  std::mutex busy;  // held by the product using the team

  // The team, locked, if a product of this size should be split and the team is free (a
  // product on another thread meanwhile, or one inside a split, runs alone); else null.
  // `units` (rows, or batch entries) of `min_units` or more per part are what gets split, if
  // the product has at least `min_flops`.
  static GemmTeam* Claim(int64_t flops, int64_t min_flops, int64_t units, int64_t min_units) {
    GemmTeam* team = current.load(std::memory_order_acquire);
    if (team == nullptr || flops < min_flops) return nullptr;
    if (units < min_units * team->team.num_threads()) return nullptr;
    return team->busy.try_lock() ? team : nullptr;
  }
  static std::atomic<GemmTeam*> current;
};
std::atomic<GemmTeam*> GemmTeam::current{nullptr};
std::mutex gemm_threads_mutex;
std::unique_ptr<GemmTeam> gemm_team;  // owned here, published through GemmTeam::current
int gemm_threads = 1;

thread_local int64_t gemm_flops = 0;

std::atomic<int64_t> relayed_products{0};  // GemmProductsRelayed

// While ParallelOnGemmThreads runs two parts, the part that ends first does not wait idle: it
// serves the other part's large products as their second half until that part ends too. Only
// the part still running can post (one job at a time), and its server cannot leave before it
// ends, so a posted job is always run.
struct Relay {
  std::atomic<int> finished{0};        // parts whose task has returned
  std::atomic<bool> serving{false};    // the first to finish is serving the other
  std::atomic<const void*> job{nullptr};
  void (*job_call)(const void*) = nullptr;

  // Runs fn on the server and alongside `mine` here, if the other part is serving; false
  // (nothing run) otherwise.
  template <typename Fn, typename Mine>
  bool Share(const Fn& fn, const Mine& mine) {
    if (!serving.load(std::memory_order_acquire)) return false;
    job_call = [](const void* f) { (*static_cast<const Fn*>(f))(); };
    job.store(&fn, std::memory_order_release);
    mine();
    while (job.load(std::memory_order_acquire) != nullptr) SpinPause();
    relayed_products.fetch_add(1, std::memory_order_relaxed);
    return true;
  }
  // Called by each part when its task has returned.
  void Finish() {
    if (finished.fetch_add(1, std::memory_order_acq_rel) != 0) return;  // the last one
    serving.store(true, std::memory_order_release);
    for (;;) {
      if (const void* f = job.load(std::memory_order_acquire)) {
        job_call(f);
        job.store(nullptr, std::memory_order_release);
      } else if (finished.load(std::memory_order_acquire) == 2) {
        return;
      } else {
        SpinPause();
      }
    }
  }
};
thread_local Relay* relay = nullptr;  // of the parallel part running on this thread

// Products GemmRaw gives to Eigen's GEMV or outer-product kernels rather than its GEMM kernel
// (per-sample adapter products in a batched GEMM: n = 1 forward, k = 1 for the weight
// gradient; a one-input layer): GEMM would pack both operands for every entry. The outer
// product rounds its multiply and add apart, where the GEMM kernel fuses them, so a caller that
// would block such a product itself must leave it to GemmRaw to keep its bits.
bool IsVectorProduct(int64_t m, int64_t n, int64_t k) { return n == 1 || m == 1 || k == 1; }

// one product on raw row-major pointers: C = alpha·op(A)·op(B) + beta·C
template <typename T>
void GemmRaw(const T* a, int64_t a_rows, int64_t a_cols, bool ta, const T* b, int64_t b_rows,
             int64_t b_cols, bool tb, T alpha, T beta, T* out, int64_t m, int64_t n,
             bool nested = false) {
  // nested: one part of a product already split by the caller, which counted its FLOPs and
  // holds the team
  const int64_t k = ta ? a_rows : a_cols;
  if (!nested) gemm_flops += 2 * m * n * k;
  if (m == 0 || n == 0) return;
  if (k == 0) {  // an empty sum: C = beta·C
    MatrixMap<T> C(out, m, n);
    if (beta == T(0)) C.setZero(); else C *= beta;
    return;
  }
  const int64_t lda = a_cols, ldb = b_cols;
  // vector shapes go to Eigen's GEMV / outer product (IsVectorProduct). Every vector operand
  // here is contiguous whatever the transpose flags.
  if (IsVectorProduct(m, n, k)) {
    VectorProduct(a, a_rows, a_cols, ta, b, b_rows, b_cols, tb, alpha, beta, out, m, n, k);
    return;
  }
  // below the split size, so the choice never depends on the thread count
  if (GoesRowByRow(m, k, tb) && 2 * m * n * k < kMinSplitFlops) {
    RowByRow(a, a_rows, a_cols, ta, b, b_rows, b_cols, tb, alpha, beta, out, m, n, k);
    return;
  }
  // each thread packs its part of the split operand and all of the other: a result much
  // wider than tall is split by columns (a [240, 2048] one: half of B each instead of all of
  // it). Near-square ones stay split by rows, which measured faster (SAC's [240, 256]: 9 %).
  const bool by_columns = n >= 4 * m;
  const int64_t units = by_columns ? n : m;
  const int64_t quantum = by_columns ? kColumnQuantum<T> : kRowQuantum;
  // contiguous blocks of C's rows (or columns), one per part; op(A)'s row r starts at
  // a + r·lda, or at a + r when A is read transposed; op(B)'s column c at b + c, or at
  // b + c·ldb when B is read transposed
  auto run_part = [&](int part, int parts) {
    const int64_t share = (units + parts - 1) / parts;
    const int64_t block = (share + quantum - 1) / quantum * quantum;
    const int64_t u0 = std::min(units, part * block), u1 = std::min(units, u0 + block);
    if (u1 <= u0) return;
    if (by_columns) {
      EigenGemm(a, lda, ta, tb ? b + u0 * ldb : b + u0, ldb, tb, alpha, beta, out + u0, n, m,
                u1 - u0, k);
    } else {
      EigenGemm(ta ? a + u0 : a + u0 * lda, lda, ta, b, ldb, tb, alpha, beta, out + u0 * n, n,
                u1 - u0, n, k);
    }
  };
  if (nested) {
    EigenGemm(a, lda, ta, b, ldb, tb, alpha, beta, out, n, m, n, k);
    return;
  }
  if (GemmTeam* team = GemmTeam::Claim(2 * m * n * k, kMinSplitFlops, units, quantum)) {
    const int parts = team->team.num_threads();
    team->team.Run([&](int part) { run_part(part, parts); });
    team->busy.unlock();
    return;
  }
  // inside a parallel part whose sibling has ended: that thread takes the second half
  if (relay != nullptr && 2 * m * n * k >= kMinSplitFlops && units >= 2 * quantum &&
      relay->Share([&] { run_part(1, 2); }, [&] { run_part(0, 2); })) {
    return;
  }
  EigenGemm(a, lda, ta, b, ldb, tb, alpha, beta, out, n, m, n, k);
}
}  // namespace

int64_t GemmFlopsOnThisThread() { return gemm_flops; }

int64_t GemmProductsRelayed() { return relayed_products.load(std::memory_order_relaxed); }

void SetGemmThreads(int threads) {
  CTXRL_CHECK_GE(threads, 1) << "SetGemmThreads";
  std::lock_guard<std::mutex> lock(gemm_threads_mutex);
  if (threads == gemm_threads) return;
  // retire the old team once no product holds it
  if (GemmTeam* old = GemmTeam::current.exchange(nullptr)) {
    old->busy.lock();
    old->busy.unlock();
  }
  gemm_team = threads > 1 ? std::make_unique<GemmTeam>(threads) : nullptr;
  GemmTeam::current.store(gemm_team.get(), std::memory_order_release);
  gemm_threads = threads;
}

void ParallelOnGemmThreads(absl::FunctionRef<void(int part, int parts)> task) {
  GemmTeam* team = GemmTeam::current.load(std::memory_order_acquire);
  if (team == nullptr || !team->busy.try_lock()) {
    task(0, 1);
    return;
  }
  // holding the team, products inside the parts run alone on their threads; a helper's
  // FLOPs move to the caller's counter
  const int parts = team->team.num_threads();
  std::atomic<int64_t> helper_flops{0};
  Relay part_relay;
  team->team.Run([&](int part) {
    const int64_t before = gemm_flops;
    if (parts == 2) relay = &part_relay;
    task(part, parts);
    if (parts == 2) {
      part_relay.Finish();
      relay = nullptr;
    }
    if (part != 0) {
      helper_flops.fetch_add(gemm_flops - before, std::memory_order_relaxed);
      gemm_flops = before;
    }
  });
  team->busy.unlock();
  gemm_flops += helper_flops.load(std::memory_order_relaxed);
}

int GemmThreads() {
  std::lock_guard<std::mutex> lock(gemm_threads_mutex);
  return gemm_threads;
}

Shape GemmShape(const Shape& a, bool transpose_a, const Shape& b, bool transpose_b) {
  CTXRL_CHECK(a.rank() == 2 && b.rank() == 2)
      << "Gemm needs rank-2 operands: a " << a.ToString() << " b " << b.ToString();
  const int64_t m = transpose_a ? a.dim(1) : a.dim(0), ka = transpose_a ? a.dim(0) : a.dim(1);
  const int64_t kb = transpose_b ? b.dim(1) : b.dim(0), n = transpose_b ? b.dim(0) : b.dim(1);
  CTXRL_CHECK_EQ(ka, kb) << "Gemm inner dimensions differ: a " << a.ToString()
                         << (transpose_a ? "ᵀ" : "") << " b " << b.ToString()
                         << (transpose_b ? "ᵀ" : "");
  return Shape({m, n});
}

template <typename T>
void Gemm(const BasicTensor<T>& a, bool transpose_a, const BasicTensor<T>& b, bool transpose_b,
          T alpha, T beta, const BasicTensor<T>& out) {
  const Shape expected = GemmShape(a.shape(), transpose_a, b.shape(), transpose_b);
  CTXRL_CHECK(out.shape() == expected) << "Gemm output " << out.ShapeString() << " for a "
                                       << a.ShapeString() << " b " << b.ShapeString();
  GemmRaw(a.data(), a.dim(0), a.dim(1), transpose_a, b.data(), b.dim(0), b.dim(1), transpose_b,
          alpha, beta, out.data(), expected.dim(0), expected.dim(1));
}

Shape BatchedGemmShape(const Shape& a, bool transpose_a, const Shape& b, bool transpose_b) {
  CTXRL_CHECK((a.rank() == 3 || a.rank() == 2) && (b.rank() == 3 || b.rank() == 2) &&
              (a.rank() == 3 || b.rank() == 3))
      << "BatchedGemm needs rank-3 operands (one may be rank 2): a " << a.ToString() << " b "
      << b.ToString();
  const int64_t batch = a.rank() == 3 ? a.dim(0) : b.dim(0);
  if (a.rank() == 3 && b.rank() == 3) {
    CTXRL_CHECK_EQ(a.dim(0), b.dim(0))
        << "BatchedGemm batch sizes differ: a " << a.ToString() << " b " << b.ToString();
  }
  const Shape a2 = a.rank() == 3 ? Shape({a.dim(1), a.dim(2)}) : a;
  const Shape b2 = b.rank() == 3 ? Shape({b.dim(1), b.dim(2)}) : b;
  const Shape mn = GemmShape(a2, transpose_a, b2, transpose_b);
  return Shape({batch, mn.dim(0), mn.dim(1)});
}

template <typename T>
void BatchedGemm(const BasicTensor<T>& a, bool transpose_a, const BasicTensor<T>& b,
                 bool transpose_b, T alpha, T beta, const BasicTensor<T>& out) {
  const Shape expected = BatchedGemmShape(a.shape(), transpose_a, b.shape(), transpose_b);
  CTXRL_CHECK(out.shape() == expected) << "BatchedGemm output " << out.ShapeString()
                                       << " for a " << a.ShapeString() << " b "
                                       << b.ShapeString();
  const int64_t batch = expected.dim(0), m = expected.dim(1), n = expected.dim(2);
  const int ra = a.rank(), rb = b.rank();
  const int64_t a_rows = a.dim(ra - 2), a_cols = a.dim(ra - 1);
  const int64_t b_rows = b.dim(rb - 2), b_cols = b.dim(rb - 1);
  const int64_t a_stride = ra == 3 ? a_rows * a_cols : 0, b_stride = rb == 3 ? b_rows * b_cols : 0;
  auto entries = [&](int64_t begin, int64_t end, bool nested) {
    for (int64_t i = begin; i < end; ++i) {
      GemmRaw(a.data() + i * a_stride, a_rows, a_cols, transpose_a, b.data() + i * b_stride,
              b_rows, b_cols, transpose_b, alpha, beta, out.data() + i * m * n, m, n, nested);
    }
  };
  // with GEMM threads, the entries (per-sample adapter products: memory-bound GEMVs) are
  // shared out in contiguous ranges; each entry's product then runs alone
  const int64_t k = transpose_a ? a_rows : a_cols;
  const int64_t flops = 2 * m * n * k * batch;
  if (GemmTeam* team = GemmTeam::Claim(flops, kMinBatchSplitFlops, batch, 1)) {
    gemm_flops += flops;
    const int parts = team->team.num_threads();
    const int64_t share = (batch + parts - 1) / parts;
    team->team.Run([&](int part) {
      entries(std::min(batch, part * share), std::min(batch, (part + 1) * share), /*nested=*/true);
    });
    team->busy.unlock();
    return;
  }
  if (relay != nullptr && flops >= kMinBatchSplitFlops && batch >= 2) {
    const int64_t half = (batch + 1) / 2;
    auto second = [&] { entries(half, batch, /*nested=*/true); };
    auto first = [&] { entries(0, half, /*nested=*/true); };
    if (relay->Share(second, first)) {
      gemm_flops += flops;
      return;
    }
  }
  entries(0, batch, /*nested=*/false);
}

// Affine's column blocks: about this many bytes of out each, so that a block, written with
// the bias, is still in L2 when the product reads it back (not a DRAM round trip per pass).
constexpr int64_t kAffineBlockBytes = int64_t{256} << 10;
// From this many rows; fewer go to the vector and row-by-row paths of GemmRaw, whose kernels
// depend on the width.
constexpr int64_t kAffineMinBlockRows = 8;

template <typename T>
void Affine(const BasicTensor<T>& x, const BasicTensor<T>& w, const BasicTensor<T>& bias,
            const BasicTensor<T>& out) {
  const Shape expected = GemmShape(x.shape(), false, w.shape(), true);
  CTXRL_CHECK(out.shape() == expected && bias.rank() == 1 && bias.dim(0) == expected.dim(1))
      << "Affine output " << out.ShapeString() << " bias " << bias.ShapeString() << " for x "
      << x.ShapeString() << " w " << w.ShapeString();
  const int64_t m = expected.dim(0), n = expected.dim(1), k = x.dim(1);
  auto fill = [&](int64_t c0, int64_t c1) {
    for (int64_t r = 0; r < m; ++r) {
      std::memcpy(out.data() + r * n + c0, bias.data() + c0,
                  static_cast<size_t>(c1 - c0) * sizeof(T));
    }
  };
  // whole-tile blocks (kColumnQuantum), as the two-thread split of Gemm makes them
  const int64_t quantum = kColumnQuantum<T>;
  const int64_t block = std::max<int64_t>(
      quantum, kAffineBlockBytes / (std::max<int64_t>(m, 1) * sizeof(T)) / quantum * quantum);
  // vector products stay with GemmRaw's kernels, whose rounding the blocks would change
  if (m < kAffineMinBlockRows || k == 0 || n <= block || IsVectorProduct(m, n, k)) {
    fill(0, n);
    GemmRaw(x.data(), m, k, false, w.data(), n, k, true, T(1), T(1), out.data(), m, n);
    return;
  }
  // columns [c0, c1) in blocks of `block`
  auto run_columns = [&](int64_t c0, int64_t c1) {
    for (int64_t b0 = c0; b0 < c1; b0 += block) {
      const int64_t b1 = std::min(c1, b0 + block);
      fill(b0, b1);
      EigenGemm(x.data(), k, false, w.data() + b0 * k, k, true, T(1), T(1), out.data() + b0, n,
                m, b1 - b0, k);
    }
  };
  // part `part` of `parts`: an even share of whole tiles
  auto run_part = [&](int part, int parts) {
    const int64_t share = ((n + parts - 1) / parts + quantum - 1) / quantum * quantum;
    run_columns(std::min(n, part * share), std::min(n, (part + 1) * share));
  };
  const int64_t flops = 2 * m * n * k;
  gemm_flops += flops;
  if (GemmTeam* team = GemmTeam::Claim(flops, kMinSplitFlops, n, quantum)) {
    const int parts = team->team.num_threads();
    team->team.Run([&](int part) { run_part(part, parts); });
    team->busy.unlock();
    return;
  }
  if (relay != nullptr && flops >= kMinSplitFlops && n >= 2 * quantum) {
    auto second = [&] { run_part(1, 2); };
    auto first = [&] { run_part(0, 2); };
    if (relay->Share(second, first)) return;
  }
  run_columns(0, n);
}

template <typename T>
BasicTensor<T> MatMul(const BasicTensor<T>& a, const BasicTensor<T>& b, bool transpose_a,
                      bool transpose_b) {
  BasicTensor<T> out = BasicTensor<T>::Empty(GemmShape(a.shape(), transpose_a, b.shape(),
                                                       transpose_b));
  Gemm(a, transpose_a, b, transpose_b, T(1), T(0), out);
  return out;
}

template <typename T>
BasicTensor<T> BatchedMatMul(const BasicTensor<T>& a, const BasicTensor<T>& b, bool transpose_a,
                             bool transpose_b) {
  BasicTensor<T> out =
      BasicTensor<T>::Empty(BatchedGemmShape(a.shape(), transpose_a, b.shape(), transpose_b));
  BatchedGemm(a, transpose_a, b, transpose_b, T(1), T(0), out);
  return out;
}

#define CTXRL_INSTANTIATE_GEMM(T)                                                              \
  template void Gemm<T>(const BasicTensor<T>&, bool, const BasicTensor<T>&, bool, T, T,        \
                        const BasicTensor<T>&);                                                \
  template void BatchedGemm<T>(const BasicTensor<T>&, bool, const BasicTensor<T>&, bool, T, T, \
                               const BasicTensor<T>&);                                         \
  template void Affine<T>(const BasicTensor<T>&, const BasicTensor<T>&, const BasicTensor<T>&,  \
                          const BasicTensor<T>&);                                              \
  template BasicTensor<T> MatMul<T>(const BasicTensor<T>&, const BasicTensor<T>&, bool, bool); \
  template BasicTensor<T> BatchedMatMul<T>(const BasicTensor<T>&, const BasicTensor<T>&, bool, \
                                           bool);
CTXRL_INSTANTIATE_GEMM(float)
CTXRL_INSTANTIATE_GEMM(double)
#undef CTXRL_INSTANTIATE_GEMM

}  // namespace ctxrl::tensor
