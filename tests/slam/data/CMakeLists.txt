kpnslam_add_test(test_slam_data SOURCES map_test.cpp map_file_test.cpp LIBS slam::slam LABELS unit)

if(KPNSLAM_BUILD_BENCHMARKS)
    find_package(benchmark REQUIRED)
    # Micro benchmark, not a test: ./bench_map [--benchmark_filter=...]
    add_executable(bench_map bench_map.cpp)
    target_include_directories(bench_map PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)
    target_link_libraries(bench_map PRIVATE slam::slam benchmark::benchmark kpnslam::warnings)
endif()
