# The two halves of a packet scene's declaration, each without the other; both
# must stop the build (run by tests/consumer/run.sh, which checks the messages):
#   -DMISTAKE=no_declaration: sdfmarch_add_packet_scene without SDFMARCH_PACKET_SCENE
#   -DMISTAKE=no_cmake:       SDFMARCH_PACKET_SCENE without sdfmarch_add_packet_scene
# and a HEADER that does not exist, which must stop the configure:
#   -DMISTAKE=no_header:      sdfmarch_add_packet_scene(... HEADER no_such_scene.hpp ...)
cmake_minimum_required(VERSION 3.16)
project(sdfmarch_mistakes LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(sdfmarch REQUIRED)
add_executable(mistake main.cpp)
target_link_libraries(mistake PRIVATE sdfmarch::sdfmarch)
if(MISTAKE STREQUAL "no_declaration")
  target_compile_definitions(mistake PRIVATE BALL_WITHOUT_DECLARATION)
endif()
if(MISTAKE STREQUAL "no_header")
  sdfmarch_add_packet_scene(mistake HEADER no_such_scene.hpp TYPE mistakes::Ball)
elseif(NOT MISTAKE STREQUAL "no_cmake")
  sdfmarch_add_packet_scene(mistake HEADER ball.hpp TYPE mistakes::Ball)
endif()
