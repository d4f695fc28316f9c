file(GLOB TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
sphimpact_add_test_suite(test_app SOURCES ${TEST_SOURCES} LIBS sphimpact_app)
# The CLI tests run the executable.
if(TARGET test_app AND TARGET sphimpact)
  add_dependencies(test_app sphimpact)
endif()
# The large-block allocator (app/large_pages.hpp), with the executable's operator new linked in
# as it is into sphimpact, when the build has it.
sphimpact_add_test_suite(test_large_pages SOURCES large_pages/test_large_pages.cpp
                         LIBS sphimpact_app)
if(SPHIMPACT_LARGE_PAGES AND TARGET test_large_pages)
  target_sources(test_large_pages PRIVATE ${PROJECT_SOURCE_DIR}/app/replace_new.cpp)
  target_compile_definitions(test_large_pages PRIVATE SPHIMPACT_LARGE_PAGES_NEW)
endif()
