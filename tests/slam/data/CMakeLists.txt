kpnslam_add_test(test_slam_data SOURCES map_test.cpp map_file_test.cpp LIBS slam::slam LABELS unit)
