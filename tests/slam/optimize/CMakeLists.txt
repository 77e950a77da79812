kpnslam_add_test(test_slam_optimize
    SOURCES lie_manifolds_test.cpp pose_optimizer_test.cpp bundle_adjuster_test.cpp pose_graph_test.cpp
            sim3_optimizer_test.cpp global_bundle_adjustment_test.cpp
    LIBS slam::slam Ceres::ceres
    LABELS unit)
# Jacobian checks reach the private cost functions; scenes come from the
# solver tests' synthetic helpers.
target_include_directories(test_slam_optimize PRIVATE ${CMAKE_SOURCE_DIR}/slam/src/optimize
                                                      ${CMAKE_SOURCE_DIR}/tests/slam/solve)

if(KPNSLAM_BUILD_BENCHMARKS)
    find_package(benchmark REQUIRED)
    # Micro benchmark, not a test: ./bench_bundle_adjust [--benchmark_filter=...]
    add_executable(bench_bundle_adjust bench_bundle_adjust.cpp)
    target_include_directories(bench_bundle_adjust PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)
    target_link_libraries(bench_bundle_adjust PRIVATE slam::slam benchmark::benchmark
                                                      kpnslam::warnings)
    target_include_directories(bench_bundle_adjust PRIVATE ${CMAKE_SOURCE_DIR}/tests/slam/solve)
endif()
