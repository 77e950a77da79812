# Tests of the daemon (governor, policy, socket, capture) and of slam-dse (dse/).
if(TARGET daemon_core)
    kpnslam_add_test(test_daemon_governor SOURCES governor_test.cpp LIBS daemon_core LABELS unit)
    kpnslam_add_test(test_daemon_battery SOURCES battery_test.cpp LIBS daemon_core LABELS unit)
    kpnslam_add_test(test_daemon_config SOURCES config_test.cpp LIBS daemon_core LABELS unit)
    kpnslam_add_test(test_daemon_policy SOURCES policy_test.cpp LIBS daemon_core LABELS unit)
    kpnslam_add_test(test_daemon_capture
        SOURCES capture_test.cpp fake_v4l2_device.cpp LIBS daemon_core LABELS unit)
    kpnslam_add_test(test_daemon_autosaver SOURCES autosaver_test.cpp LIBS daemon_core LABELS unit)
    kpnslam_add_test(test_daemon_stop_keepalive SOURCES stop_keepalive_test.cpp LIBS daemon_core LABELS unit)
    kpnslam_add_test(test_daemon_ctl_format SOURCES ctl_format_test.cpp LIBS daemon_core LABELS unit)
    kpnslam_add_test(test_daemon_control SOURCES control_test.cpp LIBS daemon_core LABELS integration)
    kpnslam_add_test(test_daemon_e2e SOURCES slamd_e2e_test.cpp LIBS daemon_core LABELS integration TIMEOUT 120)
    target_compile_definitions(test_daemon_e2e PRIVATE
        SLAMD_BIN="$<TARGET_FILE:slamd>" SLAMCTL_BIN="$<TARGET_FILE:slamctl>")
    add_dependencies(test_daemon_e2e slamd slamctl)
    # backend = kpn on synthetic:room_short: real SLAM, ~25 s on a loaded 2-core machine.
    kpnslam_add_test(test_daemon_kpn_e2e SOURCES slamd_kpn_e2e_test.cpp LIBS daemon_core LABELS integration TIMEOUT 150 RUN_SERIAL)
    target_compile_definitions(test_daemon_kpn_e2e PRIVATE
        SLAMD_BIN="$<TARGET_FILE:slamd>" SLAMCTL_BIN="$<TARGET_FILE:slamctl>")
    add_dependencies(test_daemon_kpn_e2e slamd slamctl)
    kpnslam_add_test(test_daemon_kpn_backend SOURCES kpn_backend_test.cpp LIBS daemon_core LABELS integration TIMEOUT 120 RUN_SERIAL)
    target_compile_definitions(test_daemon_kpn_backend PRIVATE KPNSLAM_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dse/CMakeLists.txt)
    add_subdirectory(dse)
endif()
