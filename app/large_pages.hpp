// Large blocks mapped on their own and advised onto transparent huge pages (2 MiB).
//
// Why: a run's big arrays (fields, rates, neighbour lists, kept pair kernels) are allocated and
// freed again as lists are rebuilt and ghosts come and go; with 4 KiB pages every fresh block
// is faulted in page by page, and the pair loops' scattered reads of neighbour rows miss the
// TLB. Debian's kernels default to transparent huge pages on request only ("madvise"). Glass
// RZ at 1e6 particles, 10 steps: the step time 7.24-7.28 -> 6.62-6.72 s, the wall time 9.9-10.2
// -> 8.1-8.2 s, peak memory -0.4%; Taylor 3D at 1e5 -18% (docs/benchmarks.md, "Session 11").
//
// app/replace_new.cpp routes operator new's large requests here (the sphimpact executable
// only; not the sanitizer builds, whose allocator must see every block).
#pragma once

#include <cstddef>

namespace sphimpact::app::large_pages {

inline constexpr std::size_t kHugePage = std::size_t(2) << 20;
// Smaller requests go to malloc: below a few huge pages the rounding and the mapping cost more
// than the pages save.
inline constexpr std::size_t kMinBlock = std::size_t(4) << 20;
// Live blocks the registry can hold; beyond that allocate() returns nullptr (malloc then).
inline constexpr std::size_t kMaxBlocks = 1024;

// A block of at least n bytes (n >= kMinBlock), aligned to kHugePage and zero-filled, advised
// for huge pages; nullptr if the mapping fails or the registry is full. Thread-safe.
void* allocate(std::size_t n) noexcept;

// Unmaps p and returns true if allocate() returned it and it is live; false (and nothing done)
// for any other pointer, such as a malloc block. Thread-safe.
bool release(void* p) noexcept;

// Blocks currently live (for the tests).
std::size_t live_blocks() noexcept;

}  // namespace sphimpact::app::large_pages
