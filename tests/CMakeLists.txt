# Tests: Catch2 v2, one executable per area, every TEST_CASE a ctest test.
# Tag a test case [slow] if it takes more than a few seconds: CI runs the fast ones also under
# ASan/UBSan (ctest -L fast).
include(Catch)

add_library(sphimpact_catch_main STATIC catch_main.cpp)
target_link_libraries(sphimpact_catch_main PUBLIC Catch2::Catch2 PRIVATE OpenMP::OpenMP_CXX)
target_include_directories(sphimpact_catch_main PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(sphimpact_catch_main PUBLIC
  SPHIMPACT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SPHIMPACT_BINARY_DIR="${PROJECT_BINARY_DIR}")

# sphimpact_add_test_suite(NAME SOURCES... LIBS libs...)
function(sphimpact_add_test_suite name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_SOURCES)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE sphimpact_catch_main ${ARG_LIBS})
  # ~[.]: hidden test cases ([.][pending]: what the code cannot pass yet) are not ctest tests.
  # Catch2 v2 matches hidden cases against an explicit spec, so they must be excluded here.
  catch_discover_tests(${name} TEST_SPEC "~[slow]~[.]" TEST_PREFIX "${name}: "
                       PROPERTIES LABELS fast)
  catch_discover_tests(${name} TEST_SPEC "[slow]~[.]" TEST_PREFIX "${name}: "
                       PROPERTIES LABELS slow)
endfunction()

add_subdirectory(material)
add_subdirectory(sph)
add_subdirectory(app)
add_subdirectory(stress)
add_subdirectory(post)
add_subdirectory(python)
