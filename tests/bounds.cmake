# test_interval checks the bounds against the vocabulary's values on the
# packets of every ISA too: the same per-ISA units as test_sdf_vocab
# (sdf_vocab.cmake sets their flags), with xsimd_baseline.cpp first.
target_sources(test_interval PRIVATE
  ${SDFMARCH_XSIMD_BASELINE_SOURCE}
  ${CMAKE_CURRENT_LIST_DIR}/sdf_vocab/lanes_sse4.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sdf_vocab/lanes_avx2.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sdf_vocab/lanes_avx512.cpp)
target_include_directories(test_interval PRIVATE ${CMAKE_CURRENT_LIST_DIR}/sdf_vocab)
