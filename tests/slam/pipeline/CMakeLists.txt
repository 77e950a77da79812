kpnslam_add_test(test_slam_pipeline SOURCES synthetic_tracking_test.cpp network_test.cpp LIBS slam::slam LABELS integration TIMEOUT 900)
kpnslam_add_test(test_slam_dataset SOURCES dataset_tracking_test.cpp LIBS slam::slam LABELS dataset TIMEOUT 1800)
kpnslam_add_test(test_slam_loop SOURCES loop_closing_test.cpp LIBS slam::slam LABELS integration TIMEOUT 1200)
