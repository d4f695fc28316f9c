// A std::vector whose resize() leaves new elements of trivial types uninitialised.
//
// Why: the neighbour list is rebuilt into a fresh array that a copy then fills completely, so
// the zero-fill std::vector does first is a whole extra pass over memory. At 1e4 particles in
// RZ (glass scene, 200 steps) that pass took 0.46-0.9 ms of each list update's ~3 ms, as long
// as the copy itself, and it ran on one thread before the parallel copy.
// Elements constructed with arguments (push_back, insert, resize(n, value)) are constructed as
// usual; only value-initialisation without arguments becomes default-initialisation.
#pragma once

#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

namespace sphimpact::sph {

template <class T, class Base = std::allocator<T>>
struct DefaultInitAllocator : Base {
  template <class U>
  struct rebind {
    using other =
        DefaultInitAllocator<U, typename std::allocator_traits<Base>::template rebind_alloc<U>>;
  };
  using Base::Base;

  template <class U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;  // default-initialisation: no zero-fill for trivial U
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    std::allocator_traits<Base>::construct(static_cast<Base&>(*this), p,
                                           std::forward<Args>(args)...);
  }
};

template <class T>
using UninitializedVector = std::vector<T, DefaultInitAllocator<T>>;

}  // namespace sphimpact::sph
