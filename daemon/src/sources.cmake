# slamd_core: everything of slamd except main(), so tests link it.
add_library(daemon_core STATIC
    # configuration and profiles
    ${CMAKE_CURRENT_LIST_DIR}/ini_file.cpp
    ${CMAKE_CURRENT_LIST_DIR}/daemon_config.cpp
    ${CMAKE_CURRENT_LIST_DIR}/slamd_options.cpp
    ${CMAKE_CURRENT_LIST_DIR}/profile_set.cpp
    ${CMAKE_CURRENT_LIST_DIR}/mapping.cpp
    # governor and battery
    ${CMAKE_CURRENT_LIST_DIR}/hysteresis.cpp
    ${CMAKE_CURRENT_LIST_DIR}/governor.cpp
    ${CMAKE_CURRENT_LIST_DIR}/sysfs_battery.cpp
    ${CMAKE_CURRENT_LIST_DIR}/battery_model.cpp
    # policy application
    ${CMAKE_CURRENT_LIST_DIR}/sysfs_file.cpp
    ${CMAKE_CURRENT_LIST_DIR}/sysfs_writer.cpp
    ${CMAKE_CURRENT_LIST_DIR}/cpufreq_control.cpp
    ${CMAKE_CURRENT_LIST_DIR}/cpuset_control.cpp
    ${CMAKE_CURRENT_LIST_DIR}/policy_applier.cpp
    # capture
    ${CMAKE_CURRENT_LIST_DIR}/pixel_convert.cpp
    ${CMAKE_CURRENT_LIST_DIR}/system_device_layer.cpp
    ${CMAKE_CURRENT_LIST_DIR}/v4l2_source.cpp
    ${CMAKE_CURRENT_LIST_DIR}/libcamera_source.cpp
    ${CMAKE_CURRENT_LIST_DIR}/reacquiring_source.cpp
    ${CMAKE_CURRENT_LIST_DIR}/replay_source.cpp
    ${CMAKE_CURRENT_LIST_DIR}/sequence_adapter.cpp
    ${CMAKE_CURRENT_LIST_DIR}/frame_pump.cpp
    # backend
    ${CMAKE_CURRENT_LIST_DIR}/passthrough_backend.cpp
    ${CMAKE_CURRENT_LIST_DIR}/kpn_slam_backend.cpp
    # control socket and daemon
    ${CMAKE_CURRENT_LIST_DIR}/event_loop.cpp
    ${CMAKE_CURRENT_LIST_DIR}/line_buffer.cpp
    ${CMAKE_CURRENT_LIST_DIR}/peer_auth.cpp
    ${CMAKE_CURRENT_LIST_DIR}/command_dispatcher.cpp
    ${CMAKE_CURRENT_LIST_DIR}/control_server.cpp
    ${CMAKE_CURRENT_LIST_DIR}/sd_notifier.cpp
    ${CMAKE_CURRENT_LIST_DIR}/stop_keepalive.cpp
    ${CMAKE_CURRENT_LIST_DIR}/autosaver.cpp
    ${CMAKE_CURRENT_LIST_DIR}/manager.cpp
    ${CMAKE_CURRENT_LIST_DIR}/manager_control.cpp
    ${CMAKE_CURRENT_LIST_DIR}/daemon_factory.cpp
    ${CMAKE_CURRENT_LIST_DIR}/daemon_runner.cpp
    ${CMAKE_CURRENT_LIST_DIR}/pose_feed.cpp
    # slamctl
    ${CMAKE_CURRENT_LIST_DIR}/ctl_client.cpp
    ${CMAKE_CURRENT_LIST_DIR}/ctl_format.cpp
)
set_target_properties(daemon_core PROPERTIES OUTPUT_NAME slamd_core)
target_include_directories(daemon_core PUBLIC ${CMAKE_CURRENT_LIST_DIR})
target_link_libraries(daemon_core
    PUBLIC kpn::kpn slam::slam nlohmann_json::nlohmann_json ${OpenCV_LIBS} PkgConfig::LIBSYSTEMD
           PkgConfig::LIBCAMERA Threads::Threads
    PRIVATE yaml-cpp kpnslam::warnings)

add_executable(slamd ${CMAKE_CURRENT_LIST_DIR}/slamd_main.cpp)
target_link_libraries(slamd PRIVATE daemon_core kpnslam::warnings)
add_executable(slamctl ${CMAKE_CURRENT_LIST_DIR}/slamctl_main.cpp)
target_link_libraries(slamctl PRIVATE daemon_core kpnslam::warnings)
# Build-tree layout the tests and docs use: <build>/daemon/slamd, <build>/daemon/slamctl.
set_target_properties(slamd slamctl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
install(TARGETS slamd slamctl RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
