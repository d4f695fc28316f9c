cmake_minimum_required(VERSION 3.25)
project(sphimpact VERSION 0.1.0 LANGUAGES C CXX)  # C: FindHDF5 probes with a C compile

# Release by default: the code is benchmarked, and Debug SPH is 20x slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SPHIMPACT_WERROR "Treat warnings as errors (CI)" OFF)
option(SPHIMPACT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SPHIMPACT_TESTS "Build the test suite" ON)
option(SPHIMPACT_FUZZ "Build the libFuzzer targets (clang; see tests/fuzz/run.sh)" OFF)
option(SPHIMPACT_NATIVE "Compile for this machine's instruction set (-march=native)" ON)
option(SPHIMPACT_LARGE_PAGES "The executable maps large blocks on transparent huge pages" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
# No contraction of a * b + c into one fused multiply-add (GCC contracts by default, also in ISO
# mode, once -march enables FMA): the rounding follows the source, so pair terms written
# antisymmetric stay antisymmetric to the bit.
add_compile_options(-ffp-contract=off)
# The sanitizer and fuzz builds stay portable: they check, they are not timed, and at -O2 GCC
# 12.2 reports its own AVX-512 intrinsics as used uninitialized (GCC bug 105593, see
# sph/CMakeLists.txt), which would hide the warning for our code in the build that checks most.
if(SPHIMPACT_NATIVE AND NOT SPHIMPACT_SANITIZE AND NOT SPHIMPACT_FUZZ)
  # AVX2/AVX-512 encodings and Eigen's wider packets: glass RZ 1e5 particle-steps/s +8%, Taylor
  # 3D +10% (docs/benchmarks.md, session 10). Results differ from the portable build's at
  # round-off (Eigen's wider packets sum in another order: 1e-13 of each field after 150 steps
  # of the Taylor 3D, concrete, plate and Sod scenes); on one machine they do not depend on the
  # thread count. Off: a binary that runs on any x86-64.
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native SPHIMPACT_HAS_MARCH_NATIVE)
  if(SPHIMPACT_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()
# app/replace_new.cpp: the executable's operator new maps large blocks itself (app/large_pages.hpp).
# Not under the sanitizers, whose allocator must see every block to check it.
if(SPHIMPACT_SANITIZE OR SPHIMPACT_FUZZ)
  set(SPHIMPACT_LARGE_PAGES OFF)
endif()
if(SPHIMPACT_WERROR)
  add_compile_options(-Werror)
endif()
if(SPHIMPACT_SANITIZE)
  # GCC 12 reports false -Wmaybe-uninitialized inside std::regex (Catch2) under ASan.
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

if(SPHIMPACT_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SPHIMPACT_FUZZ needs clang (libFuzzer): tests/fuzz/run.sh sets it")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann 1.4 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(toml11 3.7 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(fmt REQUIRED)

# Every library includes from the top: #include "material/two_phase.hpp".
include_directories(${PROJECT_SOURCE_DIR})

add_subdirectory(material)
add_subdirectory(sph)
add_subdirectory(setups)
add_subdirectory(app)
add_subdirectory(post)

if(SPHIMPACT_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(SPHIMPACT_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  add_subdirectory(tests)
endif()
