kpnslam_add_test(test_slam_io
    SOURCES reader_errors_test.cpp orbslam_settings_test.cpp tum_trajectory_test.cpp ate_test.cpp
            synthetic_sequence_test.cpp asl_roundtrip_test.cpp trajectory_plot_test.cpp
    LIBS slam::slam LABELS unit)
kpnslam_add_test(test_slam_io_dataset
    SOURCES dataset_test.cpp ate_reference_test.cpp
    LIBS slam::slam LABELS dataset)
