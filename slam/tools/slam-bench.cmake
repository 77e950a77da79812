add_executable(slam-bench ${CMAKE_CURRENT_LIST_DIR}/bench/slam_bench.cpp
                          ${CMAKE_CURRENT_LIST_DIR}/bench/idle_spinners.cpp
                          ${CMAKE_CURRENT_LIST_DIR}/bench/bench_options.cpp)
target_link_libraries(slam-bench PRIVATE slam::slam kpnslam::warnings)
target_compile_definitions(slam-bench PRIVATE KPNSLAM_CONFIG_DIR_DEFAULT="${CMAKE_SOURCE_DIR}/config")
install(TARGETS slam-bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
