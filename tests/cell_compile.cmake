# tests/test_cell_compile.cpp: the cells' tapes against recorded hashes. It
# reads the library's internal headers (src/) and two generated scenes: a
# field of 24 x 24 plinths (1,231 primitives) and a scatter of 4,000 capsules.
set(SDFMARCH_CELL_FIELD ${CMAKE_CURRENT_BINARY_DIR}/field_24x24.json)
set(SDFMARCH_CELL_SCATTER ${CMAKE_CURRENT_BINARY_DIR}/scatter_4000.json)
add_custom_command(OUTPUT ${SDFMARCH_CELL_FIELD}
  COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/gen_field_scene.py ${SDFMARCH_CELL_FIELD} --size 24
  DEPENDS ${PROJECT_SOURCE_DIR}/scripts/gen_field_scene.py
  COMMENT "Generating a field scene of 24 x 24 plinths")
add_custom_command(OUTPUT ${SDFMARCH_CELL_SCATTER}
  COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/gen_scatter_scene.py ${SDFMARCH_CELL_SCATTER} --count 4000
  DEPENDS ${PROJECT_SOURCE_DIR}/scripts/gen_scatter_scene.py
  COMMENT "Generating a scatter scene of 4,000 capsules")
add_custom_target(test_cell_compile_scenes DEPENDS ${SDFMARCH_CELL_FIELD} ${SDFMARCH_CELL_SCATTER})
add_dependencies(test_cell_compile test_cell_compile_scenes)
target_include_directories(test_cell_compile PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(test_cell_compile PRIVATE SDFMARCH_CELL_FIELD="${SDFMARCH_CELL_FIELD}"
                                                     SDFMARCH_CELL_SCATTER="${SDFMARCH_CELL_SCATTER}")
