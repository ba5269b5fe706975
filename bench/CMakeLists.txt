# Study: surface vs volume scan on the YCB scans (a reproducible command, not a timed test).
add_executable(surface_vs_volume surface_vs_volume.cpp)
target_link_libraries(surface_vs_volume PRIVATE graspmap_lib fmt::fmt)
target_compile_definitions(surface_vs_volume PRIVATE GRASPMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Google Benchmark micro-benchmarks.
add_executable(micro_bench micro_bench.cpp)
target_include_directories(micro_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(micro_bench PRIVATE graspmap_lib benchmark::benchmark)
