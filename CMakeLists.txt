cmake_minimum_required(VERSION 3.16)
project(sdfmarch VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SDFMARCH_BUILD_TESTS "Build the tests" ON)
option(SDFMARCH_BUILD_BENCH "Build the benchmarks" ON)
option(SDFMARCH_BUILD_PYTHON "Build the Python module (when pybind11 and NumPy are found)" ON)

include(GNUInstallDirs)
set(SDFMARCH_XSIMD_BASELINE_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/src/xsimd_baseline.cpp)
include(cmake/sdfmarchPacketScene.cmake)

# Debian's OpenImageIOConfig.cmake names /usr/include/opencv4; pkg-config does not.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # scene files (src/scene)
# Only xsimd's headers are used (its CMake target drags in xtl's link name).
find_path(XSIMD_INCLUDE_DIR xsimd/xsimd.hpp REQUIRED)

set(SDFMARCH_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)

add_library(sdfmarch SHARED
  src/xsimd_baseline.cpp  # first: see the file
  src/builtin.cpp
  src/builtin_packet_scenes.cpp
  src/camera.cpp
  src/compare.cpp
  src/frame.cpp
  src/framebuffer.cpp
  src/isa.cpp
  src/memory.cpp
  src/scenes.cpp
  src/settings.cpp
  src/transform.cpp
  src/packet_sse4.cpp
  src/packet_avx2.cpp
  src/packet_avx512.cpp
  src/scene/json_dom.cpp
  src/scene/loader.cpp
  src/scene/settings_by_name.cpp
  src/scene/compile.cpp
  src/scene/tree_walk.cpp
  src/scene/scene_file.cpp
  src/scene/tape_bounds.cpp
  src/scene/tape_sse4.cpp
  src/scene/tape_avx2.cpp
  src/scene/tape_avx512.cpp)
add_library(sdfmarch::sdfmarch ALIAS sdfmarch)
set_source_files_properties(src/packet_sse4.cpp PROPERTIES COMPILE_OPTIONS "${SDFMARCH_ISA_FLAGS_sse4}")
set_source_files_properties(src/packet_avx2.cpp PROPERTIES COMPILE_OPTIONS "${SDFMARCH_ISA_FLAGS_avx2}")
set_source_files_properties(src/packet_avx512.cpp PROPERTIES COMPILE_OPTIONS "${SDFMARCH_ISA_FLAGS_avx512}")
set_source_files_properties(src/scene/tape_sse4.cpp PROPERTIES COMPILE_OPTIONS "${SDFMARCH_ISA_FLAGS_sse4}")
set_source_files_properties(src/scene/tape_avx2.cpp PROPERTIES COMPILE_OPTIONS "${SDFMARCH_ISA_FLAGS_avx2}")
set_source_files_properties(src/scene/tape_avx512.cpp PROPERTIES COMPILE_OPTIONS "${SDFMARCH_ISA_FLAGS_avx512}")
set_source_files_properties(src/scene/tape_sse4.cpp src/scene/tape_avx2.cpp src/scene/tape_avx512.cpp
  PROPERTIES OBJECT_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/scene/tape_isa.inc")
if(SDFMARCH_UNINSTRUMENTED_ISA_UNITS)  # (see cmake/sdfmarchPacketScene.cmake)
  set_source_files_properties(src/scene/tape_bounds.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=all;-g0")
endif()
target_compile_definitions(sdfmarch PRIVATE SDFMARCH_HAVE_SSE4 SDFMARCH_HAVE_AVX2 SDFMARCH_HAVE_AVX512)
target_include_directories(sdfmarch PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  $<BUILD_INTERFACE:${XSIMD_INCLUDE_DIR}>)  # the installed config finds xsimd itself
target_compile_options(sdfmarch PRIVATE ${SDFMARCH_WARNINGS})
target_link_libraries(sdfmarch PRIVATE TBB::tbb nlohmann_json::nlohmann_json)
set_target_properties(sdfmarch PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION 0)

# Image files through OpenImageIO, apart from the render core: Debian's
# OpenImageIO pulls in some 260 shared libraries (0.3 s at every start).
add_library(sdfmarch_image SHARED src/image_io.cpp)
add_library(sdfmarch::image ALIAS sdfmarch_image)
set_target_properties(sdfmarch_image PROPERTIES EXPORT_NAME image VERSION ${PROJECT_VERSION} SOVERSION 0)
target_compile_options(sdfmarch_image PRIVATE ${SDFMARCH_WARNINGS})
target_link_libraries(sdfmarch_image PUBLIC sdfmarch PRIVATE PkgConfig::OIIO)

# The CLI opens sdfmarch_image on first use (src/cli/image_loader.cpp), so
# --help, info, scenes and compare start without OpenImageIO.
add_executable(sdfmarch_cli src/cli/main.cpp src/cli/commands.cpp src/cli/options.cpp src/cli/image_loader.cpp
  src/cli/frames.cpp src/mpi/cluster.cpp src/cli/scene_cmd.cpp)
set_target_properties(sdfmarch_cli PROPERTIES OUTPUT_NAME sdfmarch)
target_compile_options(sdfmarch_cli PRIVATE ${SDFMARCH_WARNINGS})
target_link_libraries(sdfmarch_cli PRIVATE sdfmarch CLI11::CLI11 ${CMAKE_DL_LIBS})
add_dependencies(sdfmarch_cli sdfmarch_image)

# MPI is optional: without it `render --frames` runs on one process.
option(SDFMARCH_WITH_MPI "Share frames and bands among the ranks of an MPI job when MPI is found" ON)
if(SDFMARCH_WITH_MPI)
  find_package(MPI COMPONENTS CXX QUIET)
endif()
if(MPI_CXX_FOUND)
  message(STATUS "sdfmarch: MPI ${MPI_CXX_VERSION} found: render shares work among MPI ranks")
  target_link_libraries(sdfmarch_cli PRIVATE MPI::MPI_CXX)
  target_compile_definitions(sdfmarch_cli PRIVATE SDFMARCH_HAVE_MPI=1)
else()
  message(STATUS "sdfmarch: no MPI: render --frames runs on one process")
endif()
include(src/viewer/viewer.cmake)  # `sdfmarch view` (SDL2 optional)

# The installed CLI finds the installed library wherever the prefix is (CMake drops the build RPATH).
set_target_properties(sdfmarch_cli PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS sdfmarch sdfmarch_image sdfmarch_cli EXPORT sdfmarchTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/sdfmarch DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT sdfmarchTargets NAMESPACE sdfmarch:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sdfmarch)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/sdfmarchConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/sdfmarchConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sdfmarch)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sdfmarchConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sdfmarchConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/sdfmarchConfigVersion.cmake
  cmake/sdfmarchPacketScene.cmake src/xsimd_baseline.cpp DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sdfmarch)

if(SDFMARCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SDFMARCH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SDFMARCH_BUILD_PYTHON)
  add_subdirectory(python)
endif()
