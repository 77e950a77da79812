# kpn: the Kahn Process Network runtime. Knows nothing of SLAM.
add_library(kpn
    src/allocator.cpp
    src/channel_base.cpp
    src/channel_status.cpp
    src/futex.cpp
    src/graph.cpp
    src/graph_snapshot.cpp
    src/graph_replicate.cpp
    src/log.cpp
    src/mapping.cpp
    src/port_base.cpp
    src/process.cpp
    src/process_registry.cpp
    src/report.cpp
    src/topology.cpp
    src/wait_strategy.cpp
)
add_library(kpn::kpn ALIAS kpn)
target_include_directories(kpn PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(kpn PUBLIC Threads::Threads PRIVATE yaml-cpp kpnslam::warnings)

find_package(nlohmann_json 3 REQUIRED)
add_subdirectory(demo)

if(KPNSLAM_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
endif()
