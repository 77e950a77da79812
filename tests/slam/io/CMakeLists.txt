kpnslam_add_test(test_slam_io
    SOURCES reader_errors_test.cpp orbslam_settings_test.cpp tum_trajectory_test.cpp ate_test.cpp
            synthetic_sequence_test.cpp asl_roundtrip_test.cpp trajectory_plot_test.cpp
    LIBS slam::slam LABELS unit)
kpnslam_add_test(test_slam_io_dataset
    SOURCES dataset_test.cpp ate_reference_test.cpp
    LIBS slam::slam LABELS dataset)

# The tools end to end: render a short scene into the ASL layout, then score
# its own ground truth against the folder read back (zero error, full cover).
if(TARGET slam-synth AND TARGET slam-ate)
    set(_rt ${CMAKE_CURRENT_BINARY_DIR}/synth_roundtrip)
    add_test(NAME slam_tools.SynthThenAte
             COMMAND sh -c "rm -rf '${_rt}' && '$<TARGET_FILE:slam-synth>' 'room_short?frames=20&seed=2' '${_rt}' && '$<TARGET_FILE:slam-ate>' '${_rt}/groundtruth_tum.txt' '${_rt}'")
    set_tests_properties(slam_tools.SynthThenAte PROPERTIES LABELS integration TIMEOUT 120
        PASS_REGULAR_EXPRESSION "ATE RMSE 0.0000 m.*coverage 100.0% \\(20 of 20")
endif()
