// Allocator for particle columns: large arrays start at a different offset within a 4 KiB page
// (a multiple of 64 bytes that cycles through the page), so that element i of the dozens of
// columns a per-particle loop streams through does not fall into one cache set. Plain allocation
// puts every large array at the same page offset (each is a fresh mmap), and a loop over 40 such
// columns then runs several times slower than the memory allows (docs/solver.md, "Memory layout
// of the columns"; the measurements in docs/performance.md, section 2026-12-17).
//
// Arrays of 2 MiB and more are also aligned to 2 MiB and marked for transparent huge pages
// (madvise; many kernels, this project's hosts among them, give huge pages only to memory so
// marked): the pair loops gather rows from all over arrays of hundreds of MB, and with 4 KiB
// pages the address translations miss (docs/performance.md, section 2026-12-17 (late night)).
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace sph {

namespace detail {
inline constexpr std::size_t kColAlign = 64;
inline constexpr std::size_t kColPage = 4096;
inline constexpr std::size_t kColStaggerMin = 64 * 1024; ///< bytes: smaller arrays as they are
inline constexpr std::size_t kHugePage = std::size_t(2) << 20; ///< arrays from this size on
/// Asks for transparent huge pages for [p, p + bytes) (p aligned to kHugePage). Only advice:
/// where the kernel declines, the memory is the same, in small pages.
inline void advise_huge_pages(void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  (void)madvise(p, bytes, MADV_HUGEPAGE);
#else
  (void)p, (void)bytes;
#endif
}
inline std::size_t column_alignment(std::size_t bytes) {
  return bytes >= kHugePage ? kHugePage : kColPage;
}
/// The next page offset: 9 cache lines on from the last (9 is prime to the 64 lines of a
/// page, so 64 allocations in a row start at 64 different offsets).
inline std::size_t next_column_offset() {
  static std::atomic<std::size_t> k{0};
  return (k.fetch_add(1, std::memory_order_relaxed) * 9 % (kColPage / kColAlign)) * kColAlign;
}
} // namespace detail

template <class T> struct ColumnAllocator {
  using value_type = T;
  ColumnAllocator() = default;
  template <class U> ColumnAllocator(const ColumnAllocator<U>&) {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes < detail::kColStaggerMin)
      return static_cast<T*>(::operator new(bytes, std::align_val_t(detail::kColAlign)));
    // [raw, raw + kColPage + off): room for the offset, the start pointer kept just before.
    const std::size_t off = detail::kColPage + detail::next_column_offset();
    const std::size_t align = detail::column_alignment(bytes);
    char* raw = static_cast<char*>(::operator new(bytes + off, std::align_val_t(align)));
    if (align == detail::kHugePage) detail::advise_huge_pages(raw, bytes + off);
    char* p = raw + off;
    reinterpret_cast<char**>(p)[-1] = raw;
    return reinterpret_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < detail::kColStaggerMin) {
      ::operator delete(p, std::align_val_t(detail::kColAlign));
      return;
    }
    ::operator delete(reinterpret_cast<char**>(p)[-1],
                      std::align_val_t(detail::column_alignment(n * sizeof(T))));
  }
  template <class U> bool operator==(const ColumnAllocator<U>&) const { return true; }
};

/// The storage of one particle column.
template <class T> using ColumnVec = std::vector<T, ColumnAllocator<T>>;

} // namespace sph
