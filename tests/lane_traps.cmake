# Scene code that packets reject fails in the plain build too (tests/lane_traps).
add_test(NAME lane_traps_fail_in_the_plain_build
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/lane_traps/check.sh ${CMAKE_CXX_COMPILER}
          ${PROJECT_SOURCE_DIR}/include ${XSIMD_INCLUDE_DIR})
