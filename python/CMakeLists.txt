# The Python module `sdfmarch` (pybind11 + NumPy), built when both are found.
# Debian's own python3 is used (its numpy and pybind11 are Debian packages),
# not whatever `python3` comes first on PATH (a pyenv build lacks them).
# Sanitizer builds (scripts/sanitizers.sh): an instrumented extension cannot be
# loaded into the uninstrumented python3 (the ASan runtime must come first).
if(CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  message(STATUS "sdfmarch Python module: off (sanitizer build: python3 itself is not instrumented)")
  return()
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python used for the sdfmarch module")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
if(NOT Python3_Development.Module_FOUND OR NOT Python3_NumPy_FOUND)
  message(STATUS "sdfmarch Python module: off (needs python3-dev and python3-numpy for ${Python3_EXECUTABLE})")
  return()
endif()
find_package(pybind11 CONFIG QUIET)  # finds Python3 above (FindPython mode)
if(NOT pybind11_FOUND)
  message(STATUS "sdfmarch Python module: off (pybind11 not found; Debian: pybind11-dev)")
  return()
endif()
message(STATUS "sdfmarch Python module: on (${Python3_EXECUTABLE}, Python ${Python3_VERSION}, pybind11 ${pybind11_VERSION})")

# The package as it is imported: build/python/sdfmarch/{__init__.py, image.py, png.py, _core*.so, _image*.so}.
set(SDFMARCH_PY_DIR ${CMAKE_CURRENT_BINARY_DIR}/sdfmarch)
file(GLOB SDFMARCH_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sdfmarch/*.py)

pybind11_add_module(sdfmarch_python_core MODULE NO_EXTRAS module.cpp)  # NO_EXTRAS: no LTO (slow links, same speed here)
pybind11_add_module(sdfmarch_python_image MODULE NO_EXTRAS image_module.cpp)
set_target_properties(sdfmarch_python_core PROPERTIES OUTPUT_NAME _core)
set_target_properties(sdfmarch_python_image PROPERTIES OUTPUT_NAME _image)
target_link_libraries(sdfmarch_python_core PRIVATE sdfmarch)
target_link_libraries(sdfmarch_python_image PRIVATE sdfmarch sdfmarch_image)
foreach(t sdfmarch_python_core sdfmarch_python_image)
  target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${t} PRIVATE ${SDFMARCH_WARNINGS})
  set_target_properties(${t} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${SDFMARCH_PY_DIR})
endforeach()
# The pure-Python files beside the extensions, refreshed at every build.
add_custom_target(sdfmarch_python_files ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${SDFMARCH_PY_DIR}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${SDFMARCH_PY_SOURCES} ${SDFMARCH_PY_DIR}
  DEPENDS ${SDFMARCH_PY_SOURCES} COMMENT "sdfmarch Python package files")
add_custom_target(sdfmarch_python ALL DEPENDS sdfmarch_python_core sdfmarch_python_image sdfmarch_python_files)

# Install beside Python's own packages under the prefix: Debian's python3
# looks in <prefix>/lib/python3.X/dist-packages for /usr/local (and takes
# PYTHONPATH for any other prefix); other Pythons in site-packages.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sys; print('dist' if any(p.endswith('dist-packages') for p in sys.path) else 'site')"
  OUTPUT_VARIABLE SDFMARCH_PY_KIND OUTPUT_STRIP_TRAILING_WHITESPACE)
set(SDFMARCH_PYTHON_INSTALL_DIR "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${SDFMARCH_PY_KIND}-packages"
  CACHE STRING "Where the sdfmarch Python package is installed, relative to the prefix")
file(RELATIVE_PATH SDFMARCH_PY_TO_LIB ${CMAKE_INSTALL_PREFIX}/${SDFMARCH_PYTHON_INSTALL_DIR}/sdfmarch
  ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR})
set_target_properties(sdfmarch_python_core sdfmarch_python_image PROPERTIES INSTALL_RPATH "$ORIGIN/${SDFMARCH_PY_TO_LIB}")
install(TARGETS sdfmarch_python_core sdfmarch_python_image LIBRARY DESTINATION ${SDFMARCH_PYTHON_INSTALL_DIR}/sdfmarch)
install(FILES ${SDFMARCH_PY_SOURCES} DESTINATION ${SDFMARCH_PYTHON_INSTALL_DIR}/sdfmarch)

if(SDFMARCH_BUILD_TESTS)
  include(tests/tests.cmake)
endif()

# python/tools/overhead.py's C++ side (not built by default).
add_executable(sdfmarch_python_overhead EXCLUDE_FROM_ALL tools/overhead.cpp)
set_target_properties(sdfmarch_python_overhead PROPERTIES OUTPUT_NAME overhead)
target_link_libraries(sdfmarch_python_overhead PRIVATE sdfmarch)
