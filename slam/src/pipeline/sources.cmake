target_sources(slam PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/sequence_source.cpp
    ${CMAKE_CURRENT_LIST_DIR}/slam_network.cpp
    ${CMAKE_CURRENT_LIST_DIR}/slam_system.cpp)
