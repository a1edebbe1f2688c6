# A standalone project that uses an installed sdfmarch (run by tests/consumer/run.sh).
cmake_minimum_required(VERSION 3.16)
project(sdfmarch_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(sdfmarch REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE sdfmarch::sdfmarch sdfmarch::image)
# The scene's packet kernels, one translation unit per ISA.
sdfmarch_add_packet_scene(consumer HEADER my_scene.hpp TYPE consumer::TwoSpheres)
