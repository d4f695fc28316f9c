// app/large_pages (large blocks on their own mappings, advised onto huge pages) and the
// executable's operator new that uses it (app/replace_new.cpp, linked into this test).
#include <catch2/catch.hpp>

#include <sys/mman.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "app/large_pages.hpp"

namespace lp = sphimpact::app::large_pages;

namespace {

bool huge_page_aligned(const void* p) {
  return reinterpret_cast<std::uintptr_t>(p) % lp::kHugePage == 0;
}

// The VmFlags line of the mapping of /proc/self/smaps that holds p ("" if none).
std::string vm_flags_of(const void* p) {
  std::ifstream smaps("/proc/self/smaps");
  const auto at = reinterpret_cast<std::uintptr_t>(p);
  bool inside = false;
  for (std::string line; std::getline(smaps, line);) {
    std::uintptr_t lo = 0, hi = 0;
    char dash = 0;
    std::istringstream head(line);
    if (head >> std::hex >> lo >> dash >> hi && dash == '-') {
      inside = lo <= at && at < hi;
      continue;
    }
    if (inside && line.rfind("VmFlags:", 0) == 0) return line;
  }
  return "";
}

// Whether the flags can be checked: a kernel with transparent huge pages (without them,
// madvise refuses and nothing else changes) and a readable /proc/self/smaps.
bool can_check_advice() {
  return std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled").good() &&
         std::ifstream("/proc/self/smaps").good();
}

}  // namespace

TEST_CASE("large blocks are aligned, zeroed, writable and released once", "[large_pages]") {
  const std::size_t before = lp::live_blocks();
  for (const std::size_t n :
       {lp::kMinBlock, lp::kMinBlock + 1, 3 * lp::kHugePage + 4095, std::size_t(37) << 20}) {
    auto* p = static_cast<unsigned char*>(lp::allocate(n));
    REQUIRE(p != nullptr);
    CHECK(huge_page_aligned(p));
    CHECK(lp::live_blocks() == before + 1);
    // First, a middle and the last byte: zero, then writable (a fault here fails the test).
    for (const std::size_t at : {std::size_t(0), n / 2, n - 1}) {
      CHECK(p[at] == 0);
      p[at] = 0xAB;
      CHECK(p[at] == 0xAB);
    }
    if (can_check_advice()) {
      // Advised: the kernel lists the mapping with the "hg" flag (VM_HUGEPAGE).
      CHECK(vm_flags_of(p).find(" hg") != std::string::npos);
    }
    CHECK(lp::release(p));
    CHECK_FALSE(lp::release(p));  // no longer live: not unmapped twice
    CHECK(lp::live_blocks() == before);
  }
}

TEST_CASE("small requests and foreign pointers are not large blocks", "[large_pages]") {
  CHECK(lp::allocate(lp::kMinBlock - 1) == nullptr);
  CHECK(lp::allocate(0) == nullptr);
  CHECK_FALSE(lp::release(nullptr));
  void* m = std::malloc(1000);
  REQUIRE(m != nullptr);
  CHECK_FALSE(lp::release(m));
  std::free(m);
  // A huge-page aligned pointer that allocate() did not return is left alone.
  void* a = std::aligned_alloc(lp::kHugePage, lp::kHugePage);
  REQUIRE(a != nullptr);
  CHECK_FALSE(lp::release(a));
  std::free(a);
}

TEST_CASE("a full registry gives nullptr, and frees again as blocks are released",
          "[large_pages]") {
  // The blocks are never touched: 1024 x 4 MiB of address space, no memory.
  std::vector<void*> blocks;
  const std::size_t free_slots = lp::kMaxBlocks - lp::live_blocks();
  for (std::size_t k = 0; k < free_slots; ++k) {
    void* p = lp::allocate(lp::kMinBlock);
    REQUIRE(p != nullptr);
    blocks.push_back(p);
  }
  CHECK(lp::live_blocks() == lp::kMaxBlocks);
  CHECK(lp::allocate(lp::kMinBlock) == nullptr);
  CHECK(lp::release(blocks.back()));
  blocks.pop_back();
  void* again = lp::allocate(lp::kMinBlock);
  CHECK(again != nullptr);
  if (again != nullptr) blocks.push_back(again);
  for (void* p : blocks)
    CHECK(lp::release(p));
  CHECK(lp::live_blocks() == lp::kMaxBlocks - free_slots);
}

TEST_CASE("threads allocating and releasing at once keep their blocks apart", "[large_pages]") {
  // Each thread fills its blocks with its own byte and checks them before releasing: two
  // threads handed the same block, or a block unmapped under its owner, fail the check.
  constexpr int kThreads = 4, kRounds = 50;
  std::vector<int> errors(kThreads, 0);
  std::vector<std::thread> pool;
  for (int t = 0; t < kThreads; ++t)
    pool.emplace_back([t, &errors] {
      for (int round = 0; round < kRounds; ++round) {
        const std::size_t n = lp::kMinBlock + std::size_t(round) * 4096;
        auto* p = static_cast<unsigned char*>(lp::allocate(n));
        if (p == nullptr) {
          ++errors[std::size_t(t)];
          continue;
        }
        for (std::size_t at = 0; at < n; at += 4096)
          p[at] = static_cast<unsigned char>(t + 1);
        std::this_thread::yield();
        for (std::size_t at = 0; at < n; at += 4096)
          if (p[at] != static_cast<unsigned char>(t + 1)) ++errors[std::size_t(t)];
        if (!lp::release(p)) ++errors[std::size_t(t)];
      }
    });
  for (auto& th : pool)
    th.join();
  for (int t = 0; t < kThreads; ++t)
    CHECK(errors[std::size_t(t)] == 0);
}

#ifdef SPHIMPACT_LARGE_PAGES_NEW
TEST_CASE("operator new maps large vectors as large blocks, small ones as before",
          "[large_pages]") {
  const std::size_t before = lp::live_blocks();
  {
    std::vector<double> big(lp::kMinBlock / sizeof(double) + 1, 1.5);
    CHECK(huge_page_aligned(big.data()));
    CHECK(lp::live_blocks() == before + 1);
    CHECK(big.front() == 1.5);
    CHECK(big.back() == 1.5);
    std::vector<double> small(1000, 2.5);
    CHECK(lp::live_blocks() == before + 1);
    CHECK(small[999] == 2.5);
    // Kept in a volatile pointer: a new/delete pair that nothing observes may be elided.
    static double* volatile array = nullptr;
    array = new double[lp::kMinBlock / sizeof(double)];
    CHECK(lp::live_blocks() == before + 2);
    delete[] array;
    CHECK(lp::live_blocks() == before + 1);
  }
  CHECK(lp::live_blocks() == before);
}
#endif
