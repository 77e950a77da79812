target_sources(slam PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/durable_file.cpp
    ${CMAKE_CURRENT_LIST_DIR}/frame.cpp
    ${CMAKE_CURRENT_LIST_DIR}/keyframe.cpp
    ${CMAKE_CURRENT_LIST_DIR}/map.cpp
    ${CMAKE_CURRENT_LIST_DIR}/map_file.cpp
    ${CMAKE_CURRENT_LIST_DIR}/map_point.cpp)
