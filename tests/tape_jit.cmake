# tests/test_tape_jit.cpp reads the library's internal headers (src/: the
# compiler's interface, to see a tape that spills).
target_include_directories(test_tape_jit PRIVATE ${PROJECT_SOURCE_DIR}/src)
