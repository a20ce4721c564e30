#pragma once
// LargeVector<T>: std::vector whose big buffers sit on transparent huge pages.
//
// Why: the mesh storage and the per-call arrays of the conditioning loops are megabytes to
// gigabytes, written once and then read in mesh order, which is random in memory. With 4 KiB pages
// every first touch of a page is a page fault (measured at 10-15 us each on the benchmark VM) and
// most random reads of a large mesh miss the TLB. A 2 MiB page needs one fault and one TLB entry for
// 512 small ones (docs/data-model.md, docs/benchmarks.md). Linux only grants huge pages to 2 MiB-
// aligned ranges of a mapping that asked for them (madvise, the default "madvise" mode of
// transparent_hugepage), so buffers from kHugeBufferMin up get their own mapping, aligned, rounded
// up to whole huge pages and advised; smaller ones, and every buffer off Linux, go to operator new
// as usual. The advice is a hint: where the kernel grants no huge page the buffer is an ordinary one.
// kHugeBufferMin is half a huge page: such a buffer saves 256 faults for one, at the price of at
// most doubling its memory (guarded smoothing of 100k faces ran 8 % faster than with a 2 MiB
// threshold, peak 50 MB instead of 39 MB; a 512 KiB threshold was slower again, zeroing whole huge
// pages for small arrays).
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace gamer {

inline constexpr std::size_t kHugePageBytes = std::size_t(2) << 20;
inline constexpr std::size_t kHugeBufferMin = kHugePageBytes / 2;

template <class T>
struct HugePageAllocator {
  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > (std::size_t(-1) - 2 * kHugePageBytes) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (!is_huge(bytes)) return static_cast<T*>(::operator new(bytes));
#if defined(__linux__)
    // Straight from mmap, not malloc: an advised range inside malloc's heap would stay there (and
    // resident) after the buffer is freed. Mapped one huge page longer, then cut to an aligned range.
    const std::size_t length = rounded(bytes);
    void* raw = ::mmap(nullptr, length + kHugePageBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const std::uintptr_t start = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t aligned = (start + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
    if (aligned > start) ::munmap(raw, aligned - start);
    if (const std::size_t tail = start + kHugePageBytes - aligned)
      ::munmap(reinterpret_cast<void*>(aligned + length), tail);
    ::madvise(reinterpret_cast<void*>(aligned), length, MADV_HUGEPAGE);  // a refusal leaves ordinary pages
    return reinterpret_cast<T*>(aligned);
#else
    return static_cast<T*>(::operator new(bytes));
#endif
  }
  void deallocate(T* p, std::size_t n) noexcept {
#if defined(__linux__)
    if (is_huge(n * sizeof(T))) {
      ::munmap(p, rounded(n * sizeof(T)));
      return;
    }
#endif
    ::operator delete(p);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept { return true; }
  template <class U>
  bool operator!=(const HugePageAllocator<U>&) const noexcept { return false; }

 private:
  static bool is_huge(std::size_t bytes) { return bytes >= kHugeBufferMin; }
  static std::size_t rounded(std::size_t bytes) { return (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes; }
};

template <class T>
using LargeVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace gamer
