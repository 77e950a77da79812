target_sources(slam PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/global_bundle_adjustment.cpp
    ${CMAKE_CURRENT_LIST_DIR}/local_mapping.cpp
    ${CMAKE_CURRENT_LIST_DIR}/loop_closing.cpp
    ${CMAKE_CURRENT_LIST_DIR}/map_matching.cpp
    ${CMAKE_CURRENT_LIST_DIR}/place_recognition.cpp
    ${CMAKE_CURRENT_LIST_DIR}/tracking.cpp)
