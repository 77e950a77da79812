kpnslam_add_test(test_slam_geometry SOURCES se3_test.cpp LIBS slam::slam LABELS unit)
