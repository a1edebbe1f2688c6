# test_abi_layout checks the public structs against tests/abi/<soname>.layout,
# the layout recorded for the library's SONAME (SDFMARCH_SOVERSION).
target_compile_definitions(test_abi_layout PRIVATE SDFMARCH_SONAME="$<TARGET_SONAME_FILE_NAME:sdfmarch>")
# The CLI opens the image library by its SONAME; test_startup looks for it by the same name.
target_compile_definitions(test_startup PRIVATE SDFMARCH_IMAGE_SONAME="$<TARGET_SONAME_FILE_NAME:sdfmarch_image>")
