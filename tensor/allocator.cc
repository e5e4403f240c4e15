#include "tensor/allocator.h"

#include <sys/mman.h>

#include <array>
#include <cstdlib>
#include <mutex>
#include <vector>

#include "base/check.h"

namespace ctxrl::tensor {
namespace {

constexpr int kNumClasses = 48;
// Under AddressSanitizer every buffer goes back to the system at once, so that a use after
// free is caught instead of hidden by the cache.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kCacheEnabled = false;
#else
constexpr bool kCacheEnabled = true;
#endif
// beyond this a cached block would pin too much memory; such blocks go straight to the system
constexpr size_t kMaxCachedBlock = size_t{1} << 30;
constexpr int64_t kMaxCachedBytes = int64_t{4} << 30;
// Blocks of a huge page or more start on one and ask the kernel for huge pages (where
// transparent huge pages are on "madvise", as on Debian 12): a pass over DMA*-SH's 16 MB of
// formed adapter weights, whose rows are 64 KB apart, then walks 8 pages instead of 4 096.
constexpr size_t kHugePage = size_t{2} << 20;

int SizeClass(size_t bytes) {
  int c = 6;  // 64 bytes minimum
  while ((size_t{1} << c) < bytes) ++c;
  return c;
}

struct Cache {
  std::mutex mutex;
  std::array<std::vector<void*>, kNumClasses> free_lists;
  AllocatorStats stats;
};

Cache& GetCache() {
  static Cache* cache = new Cache();  // never destroyed: tensors may outlive static teardown
  return *cache;
}

}  // namespace

void* AllocateBuffer(size_t bytes) {
  const int c = SizeClass(bytes == 0 ? 1 : bytes);
  const size_t block = size_t{1} << c;
  Cache& cache = GetCache();
  if (kCacheEnabled && block <= kMaxCachedBlock) {
    std::lock_guard<std::mutex> lock(cache.mutex);
    auto& list = cache.free_lists[static_cast<size_t>(c)];
    if (!list.empty()) {
      void* p = list.back();
      list.pop_back();
      ++cache.stats.cache_hits;
      cache.stats.cached_bytes -= static_cast<int64_t>(block);
      return p;
    }
    ++cache.stats.system_allocations;
  }
  const bool huge = block >= kHugePage;
  void* p = std::aligned_alloc(huge ? kHugePage : kTensorAlignment, block);
  CTXRL_CHECK(p != nullptr) << "out of memory allocating " << block << " bytes";
  // advice only: without transparent huge pages the block keeps small pages
  if (huge) madvise(p, block, MADV_HUGEPAGE);
  return p;
}

void FreeBuffer(void* pointer, size_t bytes) {
  if (pointer == nullptr) return;
  const int c = SizeClass(bytes == 0 ? 1 : bytes);
  const size_t block = size_t{1} << c;
  Cache& cache = GetCache();
  if (kCacheEnabled && block <= kMaxCachedBlock) {
    std::lock_guard<std::mutex> lock(cache.mutex);
    if (cache.stats.cached_bytes + static_cast<int64_t>(block) <= kMaxCachedBytes) {
      cache.free_lists[static_cast<size_t>(c)].push_back(pointer);
      cache.stats.cached_bytes += static_cast<int64_t>(block);
      return;
    }
  }
  std::free(pointer);
}

AllocatorStats GetAllocatorStats() {
  Cache& cache = GetCache();
  std::lock_guard<std::mutex> lock(cache.mutex);
  return cache.stats;
}

void ReleaseCachedBuffers() {
  Cache& cache = GetCache();
  std::lock_guard<std::mutex> lock(cache.mutex);
  for (auto& list : cache.free_lists) {
    for (void* p : list) std::free(p);
    list.clear();
  }
  cache.stats.cached_bytes = 0;
}

}  // namespace ctxrl::tensor
