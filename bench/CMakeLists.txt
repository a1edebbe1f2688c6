# sdfmarch_bench: Google Benchmark suite (see bench_main.cpp and scripts/bench.sh).
find_package(benchmark REQUIRED)
add_executable(sdfmarch_bench
  bench_main.cpp
  bare_field_scalar.cpp
  bare_field_sse4.cpp
  bare_field_avx2.cpp
  bare_field_avx512.cpp)
# The bare-field loops are built per ISA with the same flags as the
# library's packet kernels; the suite picks the ones the CPU runs.
set_source_files_properties(bare_field_sse4.cpp PROPERTIES COMPILE_OPTIONS "${SDFMARCH_ISA_FLAGS_sse4}")
set_source_files_properties(bare_field_avx2.cpp PROPERTIES COMPILE_OPTIONS "${SDFMARCH_ISA_FLAGS_avx2}")
set_source_files_properties(bare_field_avx512.cpp PROPERTIES COMPILE_OPTIONS "${SDFMARCH_ISA_FLAGS_avx512}")
set_source_files_properties(bare_field_scalar.cpp bare_field_sse4.cpp bare_field_avx2.cpp bare_field_avx512.cpp
  PROPERTIES OBJECT_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bare_field_impl.inc")
target_include_directories(sdfmarch_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
# (the library's internal headers: the cell compiles' benchmark, cell_compile/)
target_include_directories(sdfmarch_bench PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_compile_definitions(sdfmarch_bench PRIVATE SDFMARCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(sdfmarch_bench PRIVATE sdfmarch benchmark::benchmark)
target_compile_options(sdfmarch_bench PRIVATE ${SDFMARCH_WARNINGS})

# CI: every benchmark once on tiny images with a minimal time. It catches
# breakage (a benchmark that throws, or reports a wrong pixel count, fails
# the run) and asserts nothing about speed.
# bench_table then turns that run's JSON into the tables scripts/bench.sh writes.
if(SDFMARCH_BUILD_TESTS)
  add_test(NAME bench_smoke COMMAND sdfmarch_bench --smoke --benchmark_min_time=0.01
           --benchmark_out=${CMAKE_CURRENT_BINARY_DIR}/smoke.json --benchmark_out_format=json)
  set_tests_properties(bench_smoke PROPERTIES TIMEOUT 120 LABELS bench FIXTURES_SETUP bench_json)
  find_package(Python3 COMPONENTS Interpreter)
  if(Python3_FOUND)
    add_test(NAME bench_table COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/bench_table.py
             ${CMAKE_CURRENT_BINARY_DIR}/smoke.json --md ${CMAKE_CURRENT_BINARY_DIR}/smoke.md)
    set_tests_properties(bench_table PROPERTIES TIMEOUT 60 LABELS bench FIXTURES_REQUIRED bench_json)
    # The README's performance block, rewritten in a copy: the block is replaced whole, the rest kept.
    add_test(NAME bench_table_readme COMMAND sh -c
             "cp '${PROJECT_SOURCE_DIR}/README.md' readme_copy.md && '${Python3_EXECUTABLE}' '${PROJECT_SOURCE_DIR}/scripts/bench_table.py' smoke.json --md smoke_readme.md --readme readme_copy.md && grep -q '^| avx512 | 16 |' readme_copy.md && grep -c 'perf-table' readme_copy.md | grep -q '^2$' && tail -n 5 '${PROJECT_SOURCE_DIR}/README.md' | cmp -s - \"$(tail -n 5 readme_copy.md > readme_tail.md; echo readme_tail.md)\""
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(bench_table_readme PROPERTIES TIMEOUT 60 LABELS bench FIXTURES_REQUIRED bench_json)
  endif()
endif()

# One render, one thread, no image library: for callgrind A/B counts (see render_probe.cpp).
add_executable(render_probe render_probe.cpp)
target_link_libraries(render_probe PRIVATE sdfmarch)
target_compile_options(render_probe PRIVATE ${SDFMARCH_WARNINGS})

# sdfmarch_view_bench: the viewer's frame loop without a window (bench_view.cpp).
add_executable(sdfmarch_view_bench bench_view.cpp)
target_link_libraries(sdfmarch_view_bench PRIVATE sdfmarch_viewer_core benchmark::benchmark)
target_compile_options(sdfmarch_view_bench PRIVATE ${SDFMARCH_WARNINGS})
if(SDFMARCH_BUILD_TESTS)
  add_test(NAME view_bench_smoke COMMAND sdfmarch_view_bench --benchmark_filter=/64x36/ --benchmark_min_time=0.01)
  set_tests_properties(view_bench_smoke PROPERTIES TIMEOUT 120 LABELS bench)
endif()
