add_executable(slam-run ${CMAKE_CURRENT_LIST_DIR}/run/slam_run.cpp ${CMAKE_CURRENT_LIST_DIR}/run/run_options.cpp)
target_link_libraries(slam-run PRIVATE slam::slam kpnslam::warnings)
install(TARGETS slam-run RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
