// The floating-point environment the solver runs in: subnormal numbers flushed to zero.
//
// Why: the pair sums carry every disturbance one kernel support further at each evaluation,
// smaller by orders of magnitude at each hop, so ahead of a wave the fields of a full
// computation reach the subnormal range (below 2.2e-308), where each arithmetic operation costs
// ~100 cycles. Glass scene, RZ, 1e5 particles, first 60 steps, every row computed: the forces
// took 1.82 s with subnormals and 1.33 s without. No SI quantity of a run means anything at
// 1e-300 of its scale, so flush-to-zero (FTZ, for results) and denormals-are-zero (DAZ, for
// inputs) change nothing physical: the few values below that range become 0, as they would
// with any dormant row.
#pragma once

#if defined(__x86_64__) || defined(__i386__)
#include <pmmintrin.h>
#include <xmmintrin.h>
#endif

namespace sphimpact::sph {

// Sets FTZ and DAZ on the calling thread and on the threads of the OpenMP pool (the mode is
// per thread; threads created later inherit their creator's). Called once by the run driver
// and the test main, so that every run of the project, and its tests, take the same results.
// A no-op where the architecture has no such mode here.
inline void flush_subnormals_to_zero() {
#if defined(__x86_64__) || defined(__i386__)
  const auto set = [] {
    _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
    _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  };
  set();
#pragma omp parallel
  set();
#endif
}

}  // namespace sphimpact::sph
