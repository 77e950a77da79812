kpnslam_add_test(test_slam_solve
    SOURCES triangulation_test.cpp epipolar_test.cpp two_view_test.cpp two_view_decomposition_test.cpp
            pnp_test.cpp sim3_solver_test.cpp
    LIBS slam::slam
    LABELS unit)
# The decomposition test reaches the private two-view helpers.
target_include_directories(test_slam_solve PRIVATE ${CMAKE_SOURCE_DIR}/slam/src/solve)
