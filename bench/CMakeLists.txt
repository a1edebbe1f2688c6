find_package(benchmark REQUIRED)
add_executable(sdfmarch_bench bench_main.cpp)
target_link_libraries(sdfmarch_bench PRIVATE sdfmarch benchmark::benchmark)
target_compile_options(sdfmarch_bench PRIVATE ${SDFMARCH_WARNINGS})
