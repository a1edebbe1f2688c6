# One GoogleTest executable per tests/test_*.cpp; every test is run by ctest.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB SDFMARCH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
# The suites that run the CLI (SDFMARCH_CLI_PATH, in their source or in a
# support header they include) depend on it; the others do not wait for it,
# so building one of them alone (the TSan build of test_concurrency) does not
# compile the CLI and the viewer.
set(SDFMARCH_CLI_USES "SDFMARCH_CLI_PATH")
file(GLOB SDFMARCH_TEST_SUPPORT_HEADERS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_support.hpp)
foreach(header ${SDFMARCH_TEST_SUPPORT_HEADERS})
  file(STRINGS ${header} runs_cli REGEX "SDFMARCH_CLI_PATH" LIMIT_COUNT 1)
  if(runs_cli)
    get_filename_component(header ${header} NAME)
    string(REPLACE "." "\\." header "${header}")
    string(APPEND SDFMARCH_CLI_USES "|#include \"${header}\"")
  endif()
endforeach()
foreach(src ${SDFMARCH_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  # --as-needed: only the tests that touch image files load OpenImageIO.
  target_link_libraries(${name} PRIVATE sdfmarch sdfmarch_image GTest::gtest_main)
  target_link_options(${name} PRIVATE -Wl,--as-needed)
  target_compile_options(${name} PRIVATE ${SDFMARCH_WARNINGS})
  target_compile_definitions(${name} PRIVATE
    SDFMARCH_CLI_PATH="$<TARGET_FILE:sdfmarch_cli>"
    SDFMARCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SDFMARCH_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  file(STRINGS ${src} runs_cli REGEX "${SDFMARCH_CLI_USES}" LIMIT_COUNT 1)
  if(runs_cli)
    add_dependencies(${name} sdfmarch_cli)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)

# Extra CMake snippets (tests/*.cmake) add tests that are not GoogleTest files.
file(GLOB SDFMARCH_TEST_SNIPPETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(snippet ${SDFMARCH_TEST_SNIPPETS})
  include(${snippet})
endforeach()
