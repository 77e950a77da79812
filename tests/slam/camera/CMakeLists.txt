kpnslam_add_test(test_slam_camera SOURCES camera_test.cpp LIBS slam::slam LABELS unit)
