kpnslam_add_test(test_slam_match
    SOURCES descriptor_test.cpp rotation_histogram_test.cpp search_for_initialization_test.cpp
            search_by_projection_test.cpp search_for_triangulation_test.cpp fuse_test.cpp
    LIBS slam::slam
    LABELS unit)

if(KPNSLAM_BUILD_BENCHMARKS)
    find_package(benchmark REQUIRED)
    # Micro benchmark, not a test: ./bench_descriptor
    add_executable(bench_descriptor bench_descriptor.cpp)
    target_include_directories(bench_descriptor PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)
    target_link_libraries(bench_descriptor PRIVATE slam::slam benchmark::benchmark kpnslam::warnings)
endif()
