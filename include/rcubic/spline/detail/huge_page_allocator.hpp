#pragma once
/// @file spline/detail/huge_page_allocator.hpp
/// The allocator of the solver's buffers that grow with the keyframes (the dense output's
/// coefficients, the Newton system's blocks): a buffer of kHugePage bytes or more is aligned to
/// kHugePage and, on Linux, marked for transparent huge pages (madvise MADV_HUGEPAGE), so that
/// the kernel maps it in pieces of that size. Why: a build writes each of these buffers into
/// fresh memory (the dense output is the spline's own; the rest is freed with the build), and
/// once they outgrow what malloc keeps between allocations (10^4 keyframes and more) every
/// 4 KiB page is a page fault at its first touch, which costs more than the integration that
/// fills it (docs/benchmarks.md, "Spline build", the page_faults_per_key counter). Where the
/// kernel does not give huge pages the advice is ignored and the buffer is ordinary memory.
/// Smaller buffers are plain operator new. Stateless: every instance is interchangeable.

#include <cstddef>
#include <new>

#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace rcubic::detail {

/// A transparent huge page on x86-64 and arm64 (4 KiB base pages).
inline constexpr std::size_t kHugePage = std::size_t{2} << 20;

template <class T>
struct HugePageAllocator {
  using value_type = T;

  HugePageAllocator() = default;
  template <class U>
  explicit(false) HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  [[nodiscard]] T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugePage) return static_cast<T*>(::operator new(bytes));
    void* p = ::operator new (rounded(bytes), std::align_val_t{kHugePage});
#if defined(__linux__)
    (void)madvise(p, rounded(bytes), MADV_HUGEPAGE);  // advice: without it the pages are small
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kHugePage) {
      ::operator delete(p);
    } else {
      ::operator delete (p, std::align_val_t{kHugePage});
    }
  }
  friend bool operator==(const HugePageAllocator&, const HugePageAllocator&) noexcept {
    return true;
  }

 private:
  /// bytes rounded up to whole huge pages (madvise acts on whole pages).
  static std::size_t rounded(std::size_t bytes) noexcept {
    return (bytes + kHugePage - 1) / kHugePage * kHugePage;
  }
};

/// Gives the memory of `v`'s capacity past its size back to the kernel (madvise
/// MADV_DONTNEED on the whole pages there; Linux, buffers of kHugePage bytes or more), for a
/// buffer that is complete and kept: its last huge page would otherwise stay resident whole,
/// up to kHugePage bytes past the last element. The capacity stays valid (a page touched
/// again is a fresh zero page); nothing changes where the advice is not available.
template <class T>
void release_unused_capacity(std::vector<T, HugePageAllocator<T>>& v) noexcept {
#if defined(__linux__)
  if (v.capacity() * sizeof(T) < kHugePage) return;
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  if (page == 0 || page == static_cast<std::uintptr_t>(-1)) return;
  // Page boundaries from the addresses, the pointer from the buffer's own (no integer is
  // turned back into a pointer).
  auto* const base = reinterpret_cast<unsigned char*>(v.data());
  const auto origin = reinterpret_cast<std::uintptr_t>(base);
  const std::uintptr_t used = origin + v.size() * sizeof(T);
  const std::uintptr_t end = origin + v.capacity() * sizeof(T);
  const std::uintptr_t first = (used + page - 1) / page * page, last = end / page * page;
  if (first < last) (void)madvise(base + (first - origin), last - first, MADV_DONTNEED);
#else
  (void)v;
#endif
}

}  // namespace rcubic::detail
