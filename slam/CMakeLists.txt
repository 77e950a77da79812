# slam: monocular ORB SLAM as KPN stages. Knows nothing of cameras, sockets or
# sysfs. Split by concern; each concern lists its own sources in
# src/<concern>/sources.cmake (explicit lists, one owner each).
add_library(slam)
add_library(slam::slam ALIAS slam)
target_include_directories(slam
    PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(slam
    PUBLIC kpn::kpn Eigen3::Eigen ${OpenCV_LIBS}
    PRIVATE Ceres::ceres yaml-cpp kpnslam::warnings)

foreach(concern IN LISTS SLAM_CONCERNS)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${concern}/sources.cmake)
        include(src/${concern}/sources.cmake)
    endif()
endforeach()

# Command-line tools (slam-run, slam-ate, slam-synth, slam-bench, slam-vocab):
# one tools/<name>.cmake each.
set(SLAM_TOOLS slam-run slam-ate slam-synth slam-bench slam-vocab)
foreach(tool IN LISTS SLAM_TOOLS)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/${tool}.cmake)
        include(tools/${tool}.cmake)
    endif()
endforeach()
