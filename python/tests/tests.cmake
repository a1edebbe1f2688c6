# The Python tests (pytest with Debian's python3), one ctest entry, run by scripts/test.sh.
add_test(NAME python_module
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR} SDFMARCH_CLI=$<TARGET_FILE:sdfmarch_cli>
          SDFMARCH_TEST_TMPDIR=${CMAKE_CURRENT_BINARY_DIR}/tmp PYTHONDONTWRITEBYTECODE=1
          ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
set_tests_properties(python_module PROPERTIES TIMEOUT 600 LABELS "python")
add_test(NAME python_install
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/install.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_work
          ${SDFMARCH_PYTHON_INSTALL_DIR} ${Python3_EXECUTABLE} ${CMAKE_COMMAND})
set_tests_properties(python_install PROPERTIES TIMEOUT 300 LABELS "python;install")
