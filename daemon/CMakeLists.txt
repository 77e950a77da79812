# daemon: slamd, slamctl and slam-dse. Glues kpn and slam to cameras, sysfs,
# sockets and systemd; exports nothing.
# (The daemon sources are added here by their owner; slam-dse lives in dse/.)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dse/CMakeLists.txt)
    add_subdirectory(dse)
endif()
