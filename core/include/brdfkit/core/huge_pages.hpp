// Transparent huge pages for the large, fresh arrays of a measured table and a fit.
#pragma once

#include <cstddef>
#include <cstdint>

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

}  // namespace brdfkit::core
