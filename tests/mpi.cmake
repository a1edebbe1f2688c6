# MPI jobs through mpirun (tests/mpi/test_mpi.cpp): registered only when CMake
# found MPI, so a build without it still passes. The test runs the CLI under
# the mpiexec CMake found, with --oversubscribe (more ranks than cores) and,
# when the tests run as root (CI), --allow-run-as-root.
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
  add_executable(test_mpi ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_mpi.cpp)
  target_link_libraries(test_mpi PRIVATE sdfmarch sdfmarch_image GTest::gtest_main)
  target_compile_options(test_mpi PRIVATE ${SDFMARCH_WARNINGS})
  target_compile_definitions(test_mpi PRIVATE
    SDFMARCH_CLI_PATH="$<TARGET_FILE:sdfmarch_cli>"
    SDFMARCH_MPIEXEC="${MPIEXEC_EXECUTABLE}"
    SDFMARCH_TEST_TMPDIR="${CMAKE_CURRENT_BINARY_DIR}/tmp")
  target_include_directories(test_mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  add_dependencies(test_mpi sdfmarch_cli)
  gtest_discover_tests(test_mpi DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS mpi)
endif()
