kpnslam_add_test(test_slam_feature
    SOURCES orb_extractor_test.cpp orb_internals_test.cpp feature_grid_test.cpp
    LIBS slam::slam
    LABELS unit)
# The internals test reaches the extractor's private building blocks.
target_include_directories(test_slam_feature PRIVATE ${PROJECT_SOURCE_DIR}/slam/src)

# Micro benchmark: ./bench_orb [--benchmark_filter=...]
kpnslam_add_benchmark(bench_orb SOURCES bench_orb.cpp LIBS slam::slam)

kpnslam_add_test(test_slam_feature_dataset
    SOURCES orb_dataset_test.cpp
    LIBS slam::slam
    LABELS dataset)
