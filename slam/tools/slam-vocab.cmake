# slam-vocab: trains (from image folders, ASL sequences or procedural images)
# and inspects bag-of-words vocabularies. The procedural generator and the
# training-set reader are a small library so the vocab tests can use them.
add_library(slam_vocab_tooling STATIC
    ${CMAKE_CURRENT_LIST_DIR}/vocab/synthetic_image_generator.cpp
    ${CMAKE_CURRENT_LIST_DIR}/vocab/training_set.cpp)
target_include_directories(slam_vocab_tooling PUBLIC ${CMAKE_CURRENT_LIST_DIR}/vocab)
target_link_libraries(slam_vocab_tooling PUBLIC slam::slam PRIVATE kpnslam::warnings)

add_executable(slam-vocab ${CMAKE_CURRENT_LIST_DIR}/vocab/main.cpp)
target_link_libraries(slam-vocab PRIVATE slam_vocab_tooling kpnslam::warnings)
install(TARGETS slam-vocab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
