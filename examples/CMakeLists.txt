# examples/CMakeLists.txt: a project of your own against an installed sdfmarch.
cmake_minimum_required(VERSION 3.16)
project(embed_example LANGUAGES CXX)
find_package(sdfmarch REQUIRED)   # from CMAKE_PREFIX_PATH: the prefix you installed sdfmarch into
add_executable(embed embed.cpp)
target_link_libraries(embed PRIVATE sdfmarch::sdfmarch sdfmarch::image)  # image: PNG/EXR files
sdfmarch_add_packet_scene(embed HEADER snowman.hpp TYPE app::Snowman)   # SIMD kernels, once per ISA
