# test_view drives `sdfmarch view` headless and checks the viewer's own
# arithmetic (src/viewer/, library sdfmarch_viewer_core).
target_link_libraries(test_view PRIVATE sdfmarch_viewer_core)
if(SDFMARCH_HAVE_VIEWER)
  target_compile_definitions(test_view PRIVATE SDFMARCH_HAVE_VIEWER=1)
else()
  target_compile_definitions(test_view PRIVATE SDFMARCH_HAVE_VIEWER=0)
endif()
