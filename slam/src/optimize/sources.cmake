target_sources(slam PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/lie_manifolds.cpp
    ${CMAKE_CURRENT_LIST_DIR}/pose_chart.cpp
    ${CMAKE_CURRENT_LIST_DIR}/reprojection_costs.cpp
    ${CMAKE_CURRENT_LIST_DIR}/pose_optimizer.cpp
    ${CMAKE_CURRENT_LIST_DIR}/bundle_adjuster.cpp
    ${CMAKE_CURRENT_LIST_DIR}/pose_graph.cpp
    ${CMAKE_CURRENT_LIST_DIR}/sim3_optimizer.cpp)
