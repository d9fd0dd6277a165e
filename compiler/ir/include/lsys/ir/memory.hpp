// This machine's physical memory, which the default limits of derivation, geometry and meshing
// are sized to.
#pragma once

#include <unistd.h>

#include <cstdint>

namespace lsys {

inline std::uint64_t physical_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return std::uint64_t{8} << 30;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}

}  // namespace lsys
