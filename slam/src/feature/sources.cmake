target_sources(slam PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/feature_grid.cpp
    ${CMAKE_CURRENT_LIST_DIR}/grid_fast.cpp
    ${CMAKE_CURRENT_LIST_DIR}/orb_descriptor.cpp
    ${CMAKE_CURRENT_LIST_DIR}/orb_extractor.cpp
    ${CMAKE_CURRENT_LIST_DIR}/orb_pattern.cpp
    ${CMAKE_CURRENT_LIST_DIR}/quadtree.cpp)
