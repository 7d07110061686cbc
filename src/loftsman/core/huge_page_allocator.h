#pragma once
/// \file huge_page_allocator.h
/// An allocator for the big derived arrays (Bezier patches, extraction operators): allocations of
/// 8 MiB and more are 2 MiB aligned and advised to use transparent huge pages, because first-
/// touching hundreds of MiB in 4 KiB pages costs more than filling them (measured: 1.5 s against
/// 0.05 s for 552 MiB on the project's machines). Smaller ones use operator new. Elements are
/// default-initialised (resize() leaves trivial types unwritten): the owner fills them, possibly
/// in parallel, so every page is touched once and by the thread that fills it.

#include <cstddef>
#include <cstdlib>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace loftsman {

template <class T>
struct HugePageAllocator {
  using value_type = T;
  static constexpr std::size_t kHuge = std::size_t{8} << 20;
  static constexpr std::size_t kAlign = std::size_t{2} << 20;

  HugePageAllocator() = default;
  template <class U>
  constexpr HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHuge) return static_cast<T*>(::operator new(bytes));
    void* p = std::aligned_alloc(kAlign, (bytes + kAlign - 1) / kAlign * kAlign);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    ::madvise(p, bytes, MADV_HUGEPAGE);  // advice only: failure just means small pages
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kHuge)
      ::operator delete(p);
    else
      std::free(p);
  }
  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
};

/// A vector of big derived data (per vertex, halfedge or element of a big mesh).
template <class T>
using BigVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace loftsman
