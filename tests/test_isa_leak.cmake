# ISA leak checks (tests/isa_leak/check_isa_leaks.sh): no function that a CPU
# without AVX-512 (or AVX2, or SSE4) can reach uses those instructions.
# Needs objdump and c++filt (binutils, installed with g++).
add_library(sdfmarch_isa_leak_fixture SHARED ${CMAKE_CURRENT_LIST_DIR}/isa_leak/fixture.cpp)
target_compile_options(sdfmarch_isa_leak_fixture PRIVATE ${SDFMARCH_WARNINGS})
set(SDFMARCH_LEAK_CHECK ${CMAKE_CURRENT_LIST_DIR}/isa_leak/check_isa_leaks.sh)
add_test(NAME isa_leak_library
  COMMAND bash ${SDFMARCH_LEAK_CHECK} --require-wide $<TARGET_FILE:sdfmarch>)
add_test(NAME isa_leak_cli COMMAND bash ${SDFMARCH_LEAK_CHECK} $<TARGET_FILE:sdfmarch_cli>)
add_test(NAME isa_leak_checker_self_test
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/isa_leak/self_test.sh ${SDFMARCH_LEAK_CHECK}
          $<TARGET_FILE:sdfmarch_isa_leak_fixture>)
