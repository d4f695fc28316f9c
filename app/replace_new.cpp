// The sphimpact executable's global operator new and delete: large requests go to
// app/large_pages (their own mappings, on transparent huge pages), the rest to malloc, as
// libstdc++'s own operators do. The array, nothrow and sized forms of libstdc++ call these
// two, so replacing them covers every form but the aligned ones, which stay libstdc++'s
// (aligned_alloc and free, never seen here). Compiled into the executable and into the test
// that checks it, not into the sanitizer builds (CMakeLists.txt: SPHIMPACT_LARGE_PAGES).
#include <cstdlib>
#include <new>

#include "app/large_pages.hpp"

void* operator new(std::size_t n) {
  if (n >= sphimpact::app::large_pages::kMinBlock)
    if (void* p = sphimpact::app::large_pages::allocate(n)) return p;
  for (;;) {
    if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
    const std::new_handler handler = std::get_new_handler();
    if (handler == nullptr) throw std::bad_alloc();
    handler();
  }
}

void operator delete(void* p) noexcept {
  if (!sphimpact::app::large_pages::release(p)) std::free(p);
}

void operator delete(void* p, std::size_t) noexcept {
  operator delete(p);
}
