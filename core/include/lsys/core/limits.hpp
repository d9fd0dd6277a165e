// Default limits sized to this machine's physical memory: how many modules, elements,
// triangles or points fit before a command stops with an error instead of running out of it.
#pragma once

#include <unistd.h>

#include <cstdint>

namespace lsys::core {

inline std::uint64_t physical_memory() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return std::uint64_t{8} << 30;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page);
}

// How many items of `bytes_each` bytes fit in 1/share of the physical memory.
inline std::uint64_t items_in_memory(std::uint64_t share, std::uint64_t bytes_each) {
  return physical_memory() / share / bytes_each;
}

}  // namespace lsys::core
