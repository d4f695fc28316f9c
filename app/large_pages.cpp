// Large blocks on transparent huge pages (see large_pages.hpp). No allocation in here: this
// code runs inside operator new.
#include "app/large_pages.hpp"

#include <sys/mman.h>

#include <array>
#include <cstdint>
#include <mutex>

namespace sphimpact::app::large_pages {
namespace {

constexpr std::size_t kPage = 4096;

struct Block {
  void* start = nullptr;
  std::size_t length = 0;  // bytes mapped from start
};

// A fixed table, searched linearly under a mutex: large blocks are few (tens live in a run)
// and are allocated and freed a few times per step at most.
struct Registry {
  std::mutex mutex;
  std::array<Block, kMaxBlocks> blocks{};
  std::size_t live = 0;
};

// Constant-initialised, so usable by operator new during static initialisation.
constinit Registry registry;

std::uintptr_t round_up(std::uintptr_t value, std::size_t to) {
  return (value + to - 1) / to * to;
}

}  // namespace

void* allocate(std::size_t n) noexcept {
  if (n < kMinBlock || n > SIZE_MAX / 2) return nullptr;
  const std::size_t length = round_up(n, kPage);
  // Over-mapped by one huge page, so that an aligned start fits; the head and tail are unmapped.
  // Only the aligned 2 MiB extents become huge pages: a tail shorter than that keeps small
  // pages, so the rounding costs no resident memory.
  const std::size_t mapped = length + kHugePage;
  void* raw = mmap(nullptr, mapped, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) return nullptr;
  const auto raw_at = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t start = round_up(raw_at, kHugePage);
  if (start > raw_at) munmap(raw, start - raw_at);
  const std::size_t tail = raw_at + mapped - (start + length);
  if (tail > 0) munmap(reinterpret_cast<void*>(start + length), tail);
  void* block = reinterpret_cast<void*>(start);
  // Refused (THP disabled, an old kernel): the block keeps ordinary pages, nothing else changes.
  madvise(block, length, MADV_HUGEPAGE);
  {
    const std::lock_guard<std::mutex> lock(registry.mutex);
    for (Block& b : registry.blocks)
      if (b.start == nullptr) {
        b = {block, length};
        ++registry.live;
        return block;
      }
  }
  munmap(block, length);  // registry full
  return nullptr;
}

bool release(void* p) noexcept {
  // Every block allocate() returns is huge-page aligned; a malloc block almost never is, so
  // the registry is searched only for the rare aligned pointer.
  if (p == nullptr || reinterpret_cast<std::uintptr_t>(p) % kHugePage != 0) return false;
  Block found;
  {
    const std::lock_guard<std::mutex> lock(registry.mutex);
    for (Block& b : registry.blocks)
      if (b.start == p) {
        found = b;
        b = {};
        --registry.live;
        break;
      }
  }
  if (found.start == nullptr) return false;
  munmap(found.start, found.length);
  return true;
}

std::size_t live_blocks() noexcept {
  const std::lock_guard<std::mutex> lock(registry.mutex);
  return registry.live;
}

}  // namespace sphimpact::app::large_pages
