// Transparent huge pages for the large, fresh arrays of a measured table and a fit.
#pragma once

#include <cstddef>
#include <cstdint>

#include "brdfkit/core/parallel.hpp"

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace brdfkit::core {

/// Asks the kernel for transparent huge pages on the 2 MiB extents inside [p, p + bytes) of a
/// fresh, untouched allocation (Linux; nothing elsewhere). A MERL table as samples is ~150 MB
/// and a fit's arrays ~220 MB more: at 4 KiB a page that is ~90k page faults, ~0.5 s on the
/// 2-core VM this was measured on.
inline void advise_huge_pages(const void* p, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(p) + kHuge - 1) & ~(kHuge - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kHuge - 1);
  if (end > begin)
    madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);  // advice only
#else
  (void)p, (void)bytes;
#endif
}

/// Asks the kernel to fault in (zero) the whole pages inside [p, p + bytes) of a fresh,
/// untouched allocation now, `parts` ranges on as many threads (Linux 5.14+, MADV_POPULATE_WRITE;
/// nothing elsewhere, or where the kernel refuses). A vector's resize() would otherwise take
/// every page fault of its first touch on one thread: the kernel zeroes each page, ~0.1 s for the
/// ~125 MB of a MERL fit's prepared samples on the VM this was measured on, more when it is busy.
/// Only the kernel touches the memory: no object is read or written.
inline void populate_in_parallel(const void* p, std::size_t bytes, int parts) {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  constexpr std::uintptr_t kPage = 4096;
  const std::uintptr_t begin = (reinterpret_cast<std::uintptr_t>(p) + kPage - 1) & ~(kPage - 1);
  const std::uintptr_t end = (reinterpret_cast<std::uintptr_t>(p) + bytes) & ~(kPage - 1);
  if (end <= begin || parts < 1) return;
  const std::uintptr_t pages = (end - begin) / kPage;
  parallel_ranges(
      pages, parts,
      [&](std::size_t p0, std::size_t p1, int) {
        if (p1 > p0)  // advice only: a kernel without it leaves the faults to the first touch
          madvise(reinterpret_cast<void*>(begin + p0 * kPage), (p1 - p0) * kPage,
                  MADV_POPULATE_WRITE);
      },
      512);  // 2 MiB a part at least
#else
  (void)p, (void)bytes, (void)parts;
#endif
}

}  // namespace brdfkit::core
