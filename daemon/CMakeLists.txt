# daemon: slamd, slamctl and slam-dse. Glues kpn and slam to cameras, sysfs,
# sockets and systemd; exports nothing.
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBSYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
pkg_check_modules(LIBCAMERA REQUIRED IMPORTED_TARGET libcamera)

include(src/sources.cmake)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dse/CMakeLists.txt)
    add_subdirectory(dse)
endif()
