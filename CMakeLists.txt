cmake_minimum_required(VERSION 3.25)
project(kpnslam VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "On-board monocular visual SLAM as a Kahn Process Network")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(KPNSLAM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(KPNSLAM_BUILD_BENCHMARKS "Build the Google Benchmark executables" ON)
option(KPNSLAM_BUILD_SLAM "Build the SLAM library and its tools" ON)
option(KPNSLAM_BUILD_DAEMON "Build slamd, slamctl and slam-dse" ON)
option(KPNSLAM_WERROR "Treat warnings as errors" OFF)
option(KPNSLAM_FUZZ "Link tests/fuzz/ with libFuzzer (clang; the fuzz preset)" OFF)
set(KPNSLAM_DATA_DIR "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the shared real sequences (tests skip when absent)")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(KpnslamWarnings)

find_package(Threads REQUIRED)
find_package(yaml-cpp REQUIRED)

add_subdirectory(kpn)
if(KPNSLAM_BUILD_SLAM)
    find_package(Eigen3 3.3 REQUIRED NO_MODULE)
    find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d calib3d)
    find_package(Ceres 2 REQUIRED)
    # slam/src/<concern>/ and tests/slam/<concern>/ mirror each other.
    set(SLAM_CONCERNS geometry camera io feature match solve optimize data vocab module pipeline)
    add_subdirectory(slam)
endif()
if(KPNSLAM_BUILD_DAEMON AND KPNSLAM_BUILD_SLAM)
    add_subdirectory(daemon)
endif()

if(KPNSLAM_BUILD_TESTS)
    enable_testing()
    include(KpnslamTesting)
    add_subdirectory(tests)
endif()

install(DIRECTORY config/ DESTINATION ${CMAKE_INSTALL_SYSCONFDIR}/kpnslam OPTIONAL)

# .deb packaging, unit/udev/sysusers install rules (toolchains/, packaging/, docs/cross.md)
include(KpnslamPackaging)
