# One GoogleTest executable per tests/test_*.cpp; every test is run by ctest.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB SDFMARCH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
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
  add_dependencies(${name} sdfmarch_cli)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/tmp)

# Extra CMake snippets (tests/*.cmake) add tests that are not GoogleTest files.
file(GLOB SDFMARCH_TEST_SNIPPETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cmake)
foreach(snippet ${SDFMARCH_TEST_SNIPPETS})
  include(${snippet})
endforeach()
