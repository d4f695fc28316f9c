# app/: the sphimpact program: command line, scene files, output, the run driver.
file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/replace_new.cpp)
add_library(sphimpact_app STATIC ${APP_SOURCES} ${PROJECT_SOURCE_DIR}/cmake/empty.cpp)
target_link_libraries(sphimpact_app PUBLIC sphimpact_setups sphimpact_sph sphimpact_grid1d
                      sphimpact_material hdf5::hdf5 toml11::toml11 CLI11::CLI11 fmt::fmt)
target_include_directories(sphimpact_app SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
  add_executable(sphimpact main.cpp)
  if(SPHIMPACT_LARGE_PAGES)
    # Into the executable itself, not a static library: the replacement must win over
    # libstdc++'s operator new however the linker orders the archives.
    target_sources(sphimpact PRIVATE replace_new.cpp)
  endif()
  target_link_libraries(sphimpact PRIVATE sphimpact_app)
  set_target_properties(sphimpact PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
