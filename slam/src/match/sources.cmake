target_sources(slam PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/fuse.cpp
    ${CMAKE_CURRENT_LIST_DIR}/rotation_histogram.cpp
    ${CMAKE_CURRENT_LIST_DIR}/search_by_projection.cpp
    ${CMAKE_CURRENT_LIST_DIR}/search_for_initialization.cpp
    ${CMAKE_CURRENT_LIST_DIR}/search_for_triangulation.cpp)
