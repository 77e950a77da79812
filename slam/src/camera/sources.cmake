target_sources(slam PRIVATE ${CMAKE_CURRENT_LIST_DIR}/pinhole_camera.cpp)
