kpnslam_add_test(test_slam_match
    SOURCES descriptor_test.cpp rotation_histogram_test.cpp search_for_initialization_test.cpp
            search_by_projection_test.cpp search_for_triangulation_test.cpp fuse_test.cpp
    LIBS slam::slam
    LABELS unit)

# Micro benchmark: ./bench_descriptor
kpnslam_add_benchmark(bench_descriptor SOURCES bench_descriptor.cpp LIBS slam::slam)
