#include "base/heap_counter.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>

namespace {
std::atomic<int64_t> heap_allocations{0};
}  // namespace

void* operator new(size_t size) {
  heap_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  std::fputs("heap_counter: out of memory\n", stderr);  // no exceptions in ctxrl
  std::abort();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }

namespace ctxrl {

int64_t HeapAllocations() { return heap_allocations.load(std::memory_order_relaxed); }

}  // namespace ctxrl
