# slam-ate: ATE of a TUM trajectory against ground truth, as tools/ate.py.
add_executable(slam-ate ${CMAKE_CURRENT_LIST_DIR}/ate/main.cpp)
target_link_libraries(slam-ate PRIVATE slam::slam kpnslam::warnings)
install(TARGETS slam-ate RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
