target_sources(slam PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/triangulation.cpp
    ${CMAKE_CURRENT_LIST_DIR}/epipolar.cpp
    ${CMAKE_CURRENT_LIST_DIR}/two_view_models.cpp
    ${CMAKE_CURRENT_LIST_DIR}/two_view_motion.cpp
    ${CMAKE_CURRENT_LIST_DIR}/two_view.cpp
    ${CMAKE_CURRENT_LIST_DIR}/pnp.cpp
    ${CMAKE_CURRENT_LIST_DIR}/sim3_solver.cpp)
