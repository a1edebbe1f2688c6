# tests/test_proofs.cpp: the pruning's, the ties' and the shadow exit's rules
# tested where they are decided. It reads the library's internal headers
# (src/: the pruning trace) and a field of 40 x 40 plinths (3,411
# primitives), generated at build time by scripts/gen_field_scene.py.
set(SDFMARCH_BIG_FIELD ${CMAKE_CURRENT_BINARY_DIR}/field_40x40.json)
add_custom_command(OUTPUT ${SDFMARCH_BIG_FIELD}
  COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/gen_field_scene.py ${SDFMARCH_BIG_FIELD} --size 40
  DEPENDS ${PROJECT_SOURCE_DIR}/scripts/gen_field_scene.py
  COMMENT "Generating a field scene of 40 x 40 plinths")
add_custom_target(test_proofs_scenes DEPENDS ${SDFMARCH_BIG_FIELD})
add_dependencies(test_proofs test_proofs_scenes)
target_include_directories(test_proofs PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(test_proofs PRIVATE SDFMARCH_BIG_FIELD="${SDFMARCH_BIG_FIELD}")
# The hero with a check on the skipped-parts gate, its packet kernels per ISA.
sdfmarch_add_packet_scene(test_proofs HEADER ${CMAKE_CURRENT_LIST_DIR}/proofs/checked_gate_scene.hpp
                          TYPE gate_check::CheckedHeroScene)
