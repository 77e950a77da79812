# slam-synth: renders a synthetic scene into the EuRoC/ASL layout.
add_executable(slam-synth ${CMAKE_CURRENT_LIST_DIR}/synth/main.cpp)
target_link_libraries(slam-synth PRIVATE slam::slam kpnslam::warnings)
install(TARGETS slam-synth RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
