kpnslam_add_test(test_slam_optimize
    SOURCES lie_manifolds_test.cpp pose_optimizer_test.cpp bundle_adjuster_test.cpp pose_graph_test.cpp
            sim3_optimizer_test.cpp global_bundle_adjustment_test.cpp
    LIBS slam::slam Ceres::ceres
    LABELS unit)
# Jacobian checks reach the private cost functions; scenes come from the
# solver tests' synthetic helpers.
target_include_directories(test_slam_optimize PRIVATE ${CMAKE_SOURCE_DIR}/slam/src/optimize
                                                      ${CMAKE_SOURCE_DIR}/tests/slam/solve)

# Micro benchmark: ./bench_bundle_adjust [--benchmark_filter=...]; scenes
# from the solver tests' synthetic helpers.
kpnslam_add_benchmark(bench_bundle_adjust SOURCES bench_bundle_adjust.cpp LIBS slam::slam
                      INCLUDES ${CMAKE_SOURCE_DIR}/tests/slam/solve)
