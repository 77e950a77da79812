target_sources(slam PRIVATE ${CMAKE_CURRENT_LIST_DIR}/se3.cpp)
