# The command-line tools' option parsers, compiled from their sources.
kpnslam_add_test(test_slam_tools
    SOURCES run_options_test.cpp bench_options_test.cpp
            ${CMAKE_SOURCE_DIR}/slam/tools/run/run_options.cpp
            ${CMAKE_SOURCE_DIR}/slam/tools/bench/bench_options.cpp
    LIBS slam::slam
    LABELS unit)
target_include_directories(test_slam_tools PRIVATE ${CMAKE_SOURCE_DIR}/slam/tools/run
                                                   ${CMAKE_SOURCE_DIR}/slam/tools/bench)
