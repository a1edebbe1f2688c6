# test_sdf_vocab also evaluates the whole SDF vocabulary on packets of every
# ISA: one unit per ISA, built with the library's flags for it (the test picks
# the ones the CPU runs). xsimd_baseline.cpp comes first among them, as in the
# library: its portable copies of xsimd's plain inline functions are the ones kept.
target_sources(test_sdf_vocab PRIVATE
  ${SDFMARCH_XSIMD_BASELINE_SOURCE}
  ${CMAKE_CURRENT_LIST_DIR}/sdf_vocab/lanes_sse4.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sdf_vocab/lanes_avx2.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sdf_vocab/lanes_avx512.cpp)
target_include_directories(test_sdf_vocab PRIVATE ${CMAKE_CURRENT_LIST_DIR}/sdf_vocab)
foreach(isa sse4 avx2 avx512)
  set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/sdf_vocab/lanes_${isa}.cpp PROPERTIES
    COMPILE_OPTIONS "${SDFMARCH_ISA_FLAGS_${isa}}"
    OBJECT_DEPENDS "${CMAKE_CURRENT_LIST_DIR}/sdf_vocab/lanes_impl.inc;${CMAKE_CURRENT_LIST_DIR}/sdf_vocab/vocab_cases.hpp")
endforeach()

# examples/vocabulary.cpp draws docs/vocabulary.png (every primitive of the
# vocabulary on the scalar path); the test renders it again to a scratch file.
add_executable(sdfmarch_vocabulary_sheet ${PROJECT_SOURCE_DIR}/examples/vocabulary.cpp)
target_link_libraries(sdfmarch_vocabulary_sheet PRIVATE sdfmarch sdfmarch_image)
target_compile_options(sdfmarch_vocabulary_sheet PRIVATE ${SDFMARCH_WARNINGS})
add_test(NAME vocabulary_sheet_renders
  COMMAND sdfmarch_vocabulary_sheet ${CMAKE_CURRENT_BINARY_DIR}/tmp/vocabulary.png)
set_tests_properties(vocabulary_sheet_renders PROPERTIES TIMEOUT 120)
