# Dataset I/O, synthetic scenes and trajectory evaluation (slam/io/).
target_sources(slam PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/text_table.cpp
    ${CMAKE_CURRENT_LIST_DIR}/image_file.cpp
    ${CMAKE_CURRENT_LIST_DIR}/asl_sensor.cpp
    ${CMAKE_CURRENT_LIST_DIR}/euroc_sequence.cpp
    ${CMAKE_CURRENT_LIST_DIR}/kitti_sequence.cpp
    ${CMAKE_CURRENT_LIST_DIR}/tum_trajectory.cpp
    ${CMAKE_CURRENT_LIST_DIR}/ate.cpp
    ${CMAKE_CURRENT_LIST_DIR}/procedural_texture.cpp
    ${CMAKE_CURRENT_LIST_DIR}/synthetic_scene.cpp
    ${CMAKE_CURRENT_LIST_DIR}/synthetic_trajectory.cpp
    ${CMAKE_CURRENT_LIST_DIR}/synthetic_renderer.cpp
    ${CMAKE_CURRENT_LIST_DIR}/synthetic_sequence.cpp
    ${CMAKE_CURRENT_LIST_DIR}/orbslam_settings.cpp
    ${CMAKE_CURRENT_LIST_DIR}/asl_writer.cpp
    ${CMAKE_CURRENT_LIST_DIR}/open_sequence.cpp
    ${CMAKE_CURRENT_LIST_DIR}/trajectory_plot.cpp)
