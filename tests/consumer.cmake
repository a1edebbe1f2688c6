# Installed-package test: installs this build tree into a scratch prefix, then
# builds and runs tests/consumer (its own scene, find_package(sdfmarch),
# sdfmarch_add_packet_scene) against it, and checks that a packet scene's
# mistakes stop the configure or the build with messages naming the fix.
add_test(NAME consumer_install
  COMMAND bash ${CMAKE_CURRENT_LIST_DIR}/consumer/run.sh
          ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/consumer_work
          ${CMAKE_INSTALL_LIBDIR} ${CMAKE_COMMAND} ${CMAKE_CXX_COMPILER}
          ${CMAKE_CURRENT_LIST_DIR}/isa_leak/check_isa_leaks.sh)
# It compiles a small project with -j2: give it the machine's two cores.
set_tests_properties(consumer_install PROPERTIES TIMEOUT 600 PROCESSORS 2 LABELS "install")
