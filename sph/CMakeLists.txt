# sph/: particles, kernels, neighbours, SPH equations, integrator. Depends on material/.
file(GLOB SPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(sphimpact_sph STATIC ${SPH_SOURCES} ${PROJECT_SOURCE_DIR}/cmake/empty.cpp)
target_link_libraries(sphimpact_sph PUBLIC sphimpact_material nanoflann::nanoflann OpenMP::OpenMP_CXX)
# The pair loops take sqrt of squared distances (never negative) and read no errno: without
# errno, GCC vectorises the sqrt with the rest of the loop (sph/pair_block.hpp). Results are
# the same; only errno is not written.
set(GEOMETRY_SOLVER_OPTIONS -fno-math-errno)
if(SPHIMPACT_NATIVE AND NOT SPHIMPACT_SANITIZE AND NOT SPHIMPACT_FUZZ AND
   CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND
   CMAKE_CXX_COMPILER_VERSION VERSION_LESS 12.3)
  # GCC 12 flags its own AVX-512 intrinsics (the `__Y = __Y` of _mm256_undefined_pd, inlined
  # into Eigen's matrix-product packing for the 3D quadratic fit) as maybe-uninitialized (-O3)
  # or uninitialized (-O2): GCC bug 105593, fixed in GCC 12.3. Only this file includes that
  # product; the sanitizer build (portable, -O2) still checks it for both warnings.
  list(APPEND GEOMETRY_SOLVER_OPTIONS -Wno-maybe-uninitialized -Wno-uninitialized)
endif()
set_source_files_properties(geometry_solver.cpp PROPERTIES COMPILE_OPTIONS
                                                           "${GEOMETRY_SOLVER_OPTIONS}")
