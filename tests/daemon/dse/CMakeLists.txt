# Tests of slam-dse (daemon/dse/): flight-time arithmetic, Pareto and
# constraint filter, the model and its calibration, profiles v1, and measure
# end to end on a fake sysfs tree with a scripted power source; the shipped
# XU4 profiles are the tool's output.
if(TARGET slam_dse_core)
    kpnslam_add_test(test_dse_unit
        SOURCES flight_time_test.cpp pareto_test.cpp model_test.cpp calibration_test.cpp
                profile_file_test.cpp plot_test.cpp cli_options_test.cpp
        LIBS slam_dse_core
        LABELS unit)
    kpnslam_add_test(test_dse_measure
        SOURCES measure_test.cpp fake_board.cpp
        LIBS slam_dse_core
        LABELS integration
        TIMEOUT 120
        # Timed measurement windows of 0.12 s: with another test loading the
        # CPUs, the resume test's second run exits 1 (seen under ctest -j2,
        # not alone; cause not yet found), so these run alone.
        RUN_SERIAL)
    target_compile_definitions(test_dse_measure PRIVATE SLAM_DSE_BIN="$<TARGET_FILE:slam-dse>")
    add_dependencies(test_dse_measure slam-dse)
    # config/profiles/xu4.yaml is slam-dse's output: reruns the command in its
    # header and compares byte for byte; slamd loads it.
    kpnslam_add_test(test_dse_shipped
        SOURCES shipped_profiles_test.cpp
        LIBS slam_dse_core
        LABELS integration)
    target_compile_definitions(test_dse_shipped PRIVATE
        SLAM_DSE_BIN="$<TARGET_FILE:slam-dse>" SLAMD_BIN="$<TARGET_FILE:slamd>")
    add_dependencies(test_dse_shipped slam-dse slamd)
endif()
