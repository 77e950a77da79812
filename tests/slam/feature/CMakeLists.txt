kpnslam_add_test(test_slam_feature
    SOURCES orb_extractor_test.cpp orb_internals_test.cpp feature_grid_test.cpp
    LIBS slam::slam
    LABELS unit)
# The internals test reaches the extractor's private building blocks.
target_include_directories(test_slam_feature PRIVATE ${PROJECT_SOURCE_DIR}/slam/src)

if(KPNSLAM_BUILD_BENCHMARKS)
    find_package(benchmark REQUIRED)
    # Micro benchmark, not a test: ./bench_orb [--benchmark_filter=...]
    add_executable(bench_orb bench_orb.cpp)
    target_include_directories(bench_orb PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)
    target_link_libraries(bench_orb PRIVATE slam::slam benchmark::benchmark kpnslam::warnings)
    target_compile_definitions(bench_orb PRIVATE KPNSLAM_DATA_DIR="${KPNSLAM_DATA_DIR}")
endif()

kpnslam_add_test(test_slam_feature_dataset
    SOURCES orb_dataset_test.cpp
    LIBS slam::slam
    LABELS dataset)
