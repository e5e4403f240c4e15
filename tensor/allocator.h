// File: tensor/allocator.h
//
// A caching allocator for tensor buffers. Every buffer is 64-byte aligned (one cache line,
// one AVX-512 register). Freed buffers go back to a free list per power-of-two size class and
// are reused, so an eager training step that allocates the same activation sizes every
// iteration stops touching the system allocator (and the kernel: glibc serves ~256 KB blocks
// with mmap/munmap, a page fault per page, otherwise). Blocks of 2 MB or more start on a 2 MB
// boundary and are advised to the kernel as huge-page memory (MADV_HUGEPAGE).
#ifndef CTXRL_TENSOR_ALLOCATOR_H_
#define CTXRL_TENSOR_ALLOCATOR_H_

#include <cstddef>
#include <cstdint>

namespace ctxrl::tensor {

inline constexpr size_t kTensorAlignment = 64;

// Returns a block of at least `bytes` bytes, 64-byte-aligned (2 MB-aligned from 2 MB on; never
// null; aborts when the system is out of memory). Thread-safe.
void* AllocateBuffer(size_t bytes);
// Returns a block from AllocateBuffer(bytes) to the cache. Thread-safe.
void FreeBuffer(void* pointer, size_t bytes);

struct AllocatorStats {
  int64_t system_allocations = 0;  // blocks obtained from the system allocator
  int64_t cache_hits = 0;          // blocks served from the cache
  int64_t cached_bytes = 0;        // bytes currently held in free lists
};
AllocatorStats GetAllocatorStats();

// Returns every cached block to the system (e.g. after a large one-off computation).
void ReleaseCachedBuffers();

}  // namespace ctxrl::tensor

#endif  // CTXRL_TENSOR_ALLOCATOR_H_
