# The Python tests (pytest with Debian's python3), one ctest entry per test
# file so that ctest -j spreads them; run by scripts/test.sh.
file(GLOB SDFMARCH_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
foreach(t ${SDFMARCH_PY_TESTS})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME python_${name}
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR} SDFMARCH_CLI=$<TARGET_FILE:sdfmarch_cli>
            PYTHONDONTWRITEBYTECODE=1
            ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
  set_tests_properties(python_${name} PROPERTIES TIMEOUT 600 LABELS "python")
endforeach()
add_test(NAME python_install
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/install.sh ${CMAKE_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_work
          ${SDFMARCH_PYTHON_INSTALL_DIR} ${Python3_EXECUTABLE} ${CMAKE_COMMAND})
set_tests_properties(python_install PROPERTIES TIMEOUT 300 LABELS "python;install")
