// File: base/heap_counter.h
//
// Counts the process's heap allocations, for benchmarks that prove a path allocates nothing
// (a compiled replay) or say how much it does. Linking //base:heap_counter replaces the global
// operator new; nothing else changes.
//
//   const int64_t before = HeapAllocations();
//   graph.Forward();
//   allocations += HeapAllocations() - before;
#ifndef CTXRL_BASE_HEAP_COUNTER_H_
#define CTXRL_BASE_HEAP_COUNTER_H_

#include <cstdint>

namespace ctxrl {

// operator new calls so far, on every thread.
int64_t HeapAllocations();

}  // namespace ctxrl

#endif  // CTXRL_BASE_HEAP_COUNTER_H_
