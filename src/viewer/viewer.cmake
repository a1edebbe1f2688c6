# The interactive viewer, `sdfmarch view`.
# sdfmarch_viewer_core: its state, controls, frame loop, overlay and script
# parser, free of any window library (the CLI and the frame-loop benchmark
# use it). The window itself (src/cli/view.cpp) needs SDL2; without SDL2 at
# build time `sdfmarch view` says so and exits 2.
add_library(sdfmarch_viewer_core STATIC
  ${CMAKE_CURRENT_LIST_DIR}/view_state.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scene_source.cpp
  ${CMAKE_CURRENT_LIST_DIR}/frame_loop.cpp
  ${CMAKE_CURRENT_LIST_DIR}/overlay.cpp
  ${CMAKE_CURRENT_LIST_DIR}/script.cpp)
target_compile_options(sdfmarch_viewer_core PRIVATE ${SDFMARCH_WARNINGS})
target_link_libraries(sdfmarch_viewer_core PUBLIC sdfmarch)
find_package(Threads REQUIRED)
target_link_libraries(sdfmarch_viewer_core PUBLIC Threads::Threads)

target_sources(sdfmarch_cli PRIVATE ${PROJECT_SOURCE_DIR}/src/cli/view.cpp)
target_link_libraries(sdfmarch_cli PRIVATE sdfmarch_viewer_core)
find_package(SDL2 QUIET)
if(SDL2_FOUND AND TARGET SDL2::SDL2)
  set(SDFMARCH_HAVE_VIEWER ON)
  target_compile_definitions(sdfmarch_cli PRIVATE SDFMARCH_HAVE_SDL)
  target_link_libraries(sdfmarch_cli PRIVATE SDL2::SDL2)
  message(STATUS "sdfmarch view: SDL2 ${SDL2_VERSION} found, the viewer is built")
else()
  set(SDFMARCH_HAVE_VIEWER OFF)
  message(STATUS "sdfmarch view: SDL2 not found (libsdl2-dev), `sdfmarch view` will say it was built without a viewer")
endif()
