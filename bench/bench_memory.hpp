#pragma once
// The heap a benchmark's code holds: bench_memory.cpp replaces the global operator new and
// delete of the binary that links it, so that every allocation through them (std::vector,
// Eigen's dynamic storage goes through malloc and is not seen) adds its usable size
// (malloc_usable_size) to a live count, whose peak since the last reset is kept. Counting
// costs two relaxed atomic updates per allocation; it is always on.

#include <cstddef>

namespace rcubic::bench {

/// Bytes allocated through operator new and not yet freed, in the whole process.
std::size_t live_heap_bytes() noexcept;
/// The largest live_heap_bytes() since the last reset_peak_heap_bytes().
std::size_t peak_heap_bytes() noexcept;
/// Sets the peak to the current live count.
void reset_peak_heap_bytes() noexcept;

/// What `work` holds on the heap: `peak` the most it held at once above what was live when it
/// started, `held` what it left allocated (its result, if it returns one that is kept alive
/// by `keep`).
struct HeapUse {
  std::size_t peak = 0, held = 0;
};
template <class Work>
HeapUse heap_use(Work&& work) {
  const std::size_t before = live_heap_bytes();
  reset_peak_heap_bytes();
  auto result = work();
  const std::size_t held = live_heap_bytes() - before;
  const std::size_t peak = peak_heap_bytes() - before;
  (void)result;
  return HeapUse{peak, held};
}

}  // namespace rcubic::bench
