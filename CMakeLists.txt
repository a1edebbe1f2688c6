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
# The shared libraries' SOVERSION. The plain structs that cross them
# (RenderSettings, RenderOptions, RenderTarget, RenderStats, Camera, ...) are
# part of the ABI: a change to their layout needs a bump here, and
# test_abi_layout checks it against the layout recorded for this SONAME in
# tests/abi/ (docs/embedding.md, "ABI").
set(SDFMARCH_SOVERSION 2)
set(SDFMARCH_XSIMD_BASELINE_SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/src/core/xsimd_baseline.cpp)
include(cmake/sdfmarchPacketScene.cmake)

# Debian's OpenImageIOConfig.cmake names /usr/include/opencv4; pkg-config does not.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OIIO REQUIRED IMPORTED_TARGET OpenImageIO)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)  # scene files (src/scene_file)
# Only xsimd's headers are used (its CMake target drags in xtl's link name).
find_path(XSIMD_INCLUDE_DIR xsimd/xsimd.hpp REQUIRED)
# xbyak (header only): the x86 code the compiled tapes run (src/tape/tape_jit.cpp).
find_path(XBYAK_INCLUDE_DIR xbyak/xbyak.h)
if(NOT XBYAK_INCLUDE_DIR)
  message(FATAL_ERROR "xbyak not found (xbyak/xbyak.h): install Debian's libxbyak-dev")
endif()

set(SDFMARCH_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wno-unused-parameter)

# src/ by concept: core/ (settings, camera, frame set-up and tile scheduler,
# ISA choice, memory), builtin/ (the library's own scenes and their per-ISA
# kernel units), scene_file/ (JSON -> node tree, the oracle's tree walk),
# tape/ (the tape compiler, its interpreter, pruned region tapes), image/
# (the image-file library), cli/, viewer/, mpi/. include/sdfmarch/detail/
# holds the kernels: packet/, scalar/ (the oracle), shading/.
add_library(sdfmarch SHARED
  src/core/xsimd_baseline.cpp  # first: see the file
  src/core/camera.cpp
  src/core/compare.cpp
  src/core/frame.cpp
  src/core/hit_order.cpp
  src/core/framebuffer.cpp
  src/core/isa.cpp
  src/core/memory.cpp
  src/core/settings.cpp
  src/core/testing_hooks.cpp
  src/core/transform.cpp
  src/builtin/builtin.cpp
  src/builtin/builtin_packet_scenes.cpp
  src/builtin/scenes.cpp
  src/scene_file/json_dom.cpp
  src/scene_file/loader.cpp
  src/scene_file/settings_by_name.cpp
  src/scene_file/oracle_tree_walk.cpp
  src/scene_file/scene_file.cpp
  src/scene_file/bounding_boxes.cpp
  src/tape/tape_compiler.cpp
  src/tape/tape_listing.cpp
  src/tape/tape_jit.cpp
  src/tape/region_tapes.cpp)
add_library(sdfmarch::sdfmarch ALIAS sdfmarch)
set(SDFMARCH_ISA_DEFINITIONS SDFMARCH_HAVE_SSE4 SDFMARCH_HAVE_AVX2 SDFMARCH_HAVE_AVX512)
target_compile_definitions(sdfmarch PRIVATE ${SDFMARCH_ISA_DEFINITIONS})
target_include_directories(sdfmarch PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  $<BUILD_INTERFACE:${XSIMD_INCLUDE_DIR}>)  # the installed config finds xsimd itself
target_include_directories(sdfmarch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${XBYAK_INCLUDE_DIR})
target_compile_options(sdfmarch PRIVATE ${SDFMARCH_WARNINGS})
target_link_libraries(sdfmarch PRIVATE TBB::tbb nlohmann_json::nlohmann_json)
set_target_properties(sdfmarch PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${SDFMARCH_SOVERSION})
# Exported: a consumer's compiler gets C++17 even where it defaults to C++14 (clang 14).
target_compile_features(sdfmarch PUBLIC cxx_std_17)

# The library's kernel units: the packet kernels of the built-in scenes and of
# scene files once per ISA, and the tape run on intervals (tape_bounds.cpp: one
# huge computed-goto function). They are most of the library's compile time,
# so they are a target of their own, sdfmarch_kernels (an OBJECT library: its
# objects go into libsdfmarch.so whole, after the library's own objects, so
# xsimd_baseline.cpp stays first in link order). They include neither TBB nor
# nlohmann_json: the include directories and definitions below are all they get.
#
# SDFMARCH_PREBUILT_KERNELS=<build dir>/sdfmarch_kernels.cmake (the file every
# build that compiles them writes) links that build's objects instead of
# compiling them. The sanitizer builds (scripts/sanitizers.sh) take them from
# the Release build: they would be uninstrumented there anyway (see
# cmake/sdfmarchPacketScene.cmake) and took most of each sanitizer build's
# time. So a sanitizer build runs Release kernels (-O3 -DNDEBUG) inside an
# -O1 -g1 build; the two agree on every type (no header depends on NDEBUG),
# and the kernels were not instrumented before either. The objects are not
# rebuilt from the sanitizer build dir: build target sdfmarch_kernels in the
# other build first (scripts/sanitizers.sh does).
# Longest first (tape_bounds, then the tape units, then the packet units;
# docs/testing.md has their compile times): builds start them in this order,
# and the longest started last would leave a core idle.
set(SDFMARCH_KERNEL_SOURCES
  src/tape/tape_bounds.cpp
  src/tape/tape_sse4.cpp src/tape/tape_avx2.cpp src/tape/tape_avx512.cpp
  src/builtin/packet_sse4.cpp src/builtin/packet_avx2.cpp src/builtin/packet_avx512.cpp)
set(SDFMARCH_PREBUILT_KERNELS "" CACHE FILEPATH
  "sdfmarch_kernels.cmake of another build of this source: link its kernel objects instead of compiling them")
if(SDFMARCH_PREBUILT_KERNELS)
  if(NOT EXISTS "${SDFMARCH_PREBUILT_KERNELS}")
    message(FATAL_ERROR "SDFMARCH_PREBUILT_KERNELS: no such file: ${SDFMARCH_PREBUILT_KERNELS} (configure that build first)")
  endif()
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${SDFMARCH_PREBUILT_KERNELS}")
  include("${SDFMARCH_PREBUILT_KERNELS}")
  if(NOT SDFMARCH_PREBUILT_KERNELS_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
    message(FATAL_ERROR "SDFMARCH_PREBUILT_KERNELS: ${SDFMARCH_PREBUILT_KERNELS} was built from "
                        "${SDFMARCH_PREBUILT_KERNELS_SOURCE_DIR}, not from this source (${CMAKE_CURRENT_SOURCE_DIR})")
  endif()
  if(NOT SDFMARCH_PREBUILT_KERNELS_COMPILER STREQUAL "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
    message(FATAL_ERROR "SDFMARCH_PREBUILT_KERNELS: built with ${SDFMARCH_PREBUILT_KERNELS_COMPILER}, "
                        "this build uses ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")
  endif()
  foreach(obj ${SDFMARCH_PREBUILT_KERNEL_OBJECTS})
    if(NOT EXISTS "${obj}")
      message(FATAL_ERROR "SDFMARCH_PREBUILT_KERNELS: ${obj} is missing: build target sdfmarch_kernels "
                          "in ${SDFMARCH_PREBUILT_KERNELS_BINARY_DIR} first")
    endif()
  endforeach()
  message(STATUS "sdfmarch: kernel units prebuilt (${SDFMARCH_PREBUILT_KERNELS_BUILD_TYPE}) in ${SDFMARCH_PREBUILT_KERNELS_BINARY_DIR}")
  add_library(sdfmarch_kernels OBJECT IMPORTED)
  set_target_properties(sdfmarch_kernels PROPERTIES IMPORTED_OBJECTS "${SDFMARCH_PREBUILT_KERNEL_OBJECTS}")
else()
  add_library(sdfmarch_kernels OBJECT ${SDFMARCH_KERNEL_SOURCES})
  set_target_properties(sdfmarch_kernels PROPERTIES POSITION_INDEPENDENT_CODE ON)  # they go into a shared library
  target_compile_definitions(sdfmarch_kernels PRIVATE ${SDFMARCH_ISA_DEFINITIONS})
  target_include_directories(sdfmarch_kernels PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src $<TARGET_PROPERTY:sdfmarch,INTERFACE_INCLUDE_DIRECTORIES>)
  target_compile_options(sdfmarch_kernels PRIVATE ${SDFMARCH_WARNINGS})
  foreach(isa sse4 avx2 avx512)
    set_source_files_properties(src/builtin/packet_${isa}.cpp src/tape/tape_${isa}.cpp PROPERTIES COMPILE_OPTIONS "${SDFMARCH_ISA_FLAGS_${isa}}")
    set_source_files_properties(src/tape/tape_${isa}.cpp PROPERTIES OBJECT_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/tape/tape_isa.inc")
  endforeach()
  if(SDFMARCH_UNINSTRUMENTED_ISA_UNITS)  # (see cmake/sdfmarchPacketScene.cmake)
    set_source_files_properties(src/tape/tape_bounds.cpp PROPERTIES COMPILE_OPTIONS "-fno-sanitize=all;-g0")
  endif()
  file(GENERATE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/sdfmarch_kernels.cmake" CONTENT
"# Written by CMake: the kernel objects of this build (target sdfmarch_kernels),
# for another build of the same source: -DSDFMARCH_PREBUILT_KERNELS=<this file>.
set(SDFMARCH_PREBUILT_KERNEL_OBJECTS \"$<TARGET_OBJECTS:sdfmarch_kernels>\")
set(SDFMARCH_PREBUILT_KERNELS_SOURCE_DIR \"${CMAKE_CURRENT_SOURCE_DIR}\")
set(SDFMARCH_PREBUILT_KERNELS_BINARY_DIR \"${CMAKE_CURRENT_BINARY_DIR}\")
set(SDFMARCH_PREBUILT_KERNELS_COMPILER \"${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}\")
set(SDFMARCH_PREBUILT_KERNELS_BUILD_TYPE \"${CMAKE_BUILD_TYPE}\")
")
endif()
target_sources(sdfmarch PRIVATE $<TARGET_OBJECTS:sdfmarch_kernels>)

# Image files through OpenImageIO, apart from the render core: Debian's
# OpenImageIO pulls in some 260 shared libraries (0.3 s at every start).
add_library(sdfmarch_image SHARED src/image/image_io.cpp)
add_library(sdfmarch::image ALIAS sdfmarch_image)
set_target_properties(sdfmarch_image PROPERTIES EXPORT_NAME image VERSION ${PROJECT_VERSION} SOVERSION ${SDFMARCH_SOVERSION})
target_compile_options(sdfmarch_image PRIVATE ${SDFMARCH_WARNINGS})
target_link_libraries(sdfmarch_image PUBLIC sdfmarch PRIVATE PkgConfig::OIIO)

# The CLI opens sdfmarch_image on first use (src/cli/image_loader.cpp), so
# --help, info, scenes and compare start without OpenImageIO.
add_executable(sdfmarch_cli src/cli/main.cpp src/cli/commands.cpp src/cli/options.cpp src/cli/image_loader.cpp
  src/cli/frames.cpp src/mpi/cluster.cpp src/cli/scene_cmd.cpp)
set_target_properties(sdfmarch_cli PROPERTIES OUTPUT_NAME sdfmarch)
target_compile_options(sdfmarch_cli PRIVATE ${SDFMARCH_WARNINGS})
target_link_libraries(sdfmarch_cli PRIVATE sdfmarch CLI11::CLI11 ${CMAKE_DL_LIBS})
target_compile_definitions(sdfmarch_cli PRIVATE SDFMARCH_IMAGE_SONAME="$<TARGET_SONAME_FILE_NAME:sdfmarch_image>")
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
  cmake/sdfmarchPacketScene.cmake src/core/xsimd_baseline.cpp DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sdfmarch)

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
