# test_gamma_bytes checks the gamma table against the pow path on packets of
# every ISA: one unit per ISA, built with the library's flags for it (the test
# picks the ones the CPU runs), xsimd_baseline.cpp first as in the library.
target_sources(test_gamma_bytes PRIVATE
  ${SDFMARCH_XSIMD_BASELINE_SOURCE}
  ${CMAKE_CURRENT_LIST_DIR}/gamma_bytes/gamma_sse4.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gamma_bytes/gamma_avx2.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gamma_bytes/gamma_avx512.cpp)
target_include_directories(test_gamma_bytes PRIVATE ${CMAKE_CURRENT_LIST_DIR}/gamma_bytes)
foreach(isa sse4 avx2 avx512)
  set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/gamma_bytes/gamma_${isa}.cpp PROPERTIES
    COMPILE_OPTIONS "${SDFMARCH_ISA_FLAGS_${isa}}"
    OBJECT_DEPENDS "${CMAKE_CURRENT_LIST_DIR}/gamma_bytes/gamma_impl.inc")
endforeach()
