# The odd-material-id scene's packet kernels, one unit per ISA, for test_material_ids.
sdfmarch_add_packet_scene(test_material_ids HEADER ${CMAKE_CURRENT_LIST_DIR}/material_ids/odd_id_scene.hpp
                          TYPE odd_ids::OddIdScene)
