target_sources(slam PRIVATE
    ${CMAKE_CURRENT_LIST_DIR}/bow_vector.cpp
    ${CMAKE_CURRENT_LIST_DIR}/feature_vector.cpp
    ${CMAKE_CURRENT_LIST_DIR}/vocabulary_file.cpp
    ${CMAKE_CURRENT_LIST_DIR}/vocabulary.cpp
    ${CMAKE_CURRENT_LIST_DIR}/k_majority.cpp
    ${CMAKE_CURRENT_LIST_DIR}/vocabulary_trainer.cpp
    ${CMAKE_CURRENT_LIST_DIR}/keyframe_database.cpp
    ${CMAKE_CURRENT_LIST_DIR}/bow_matcher.cpp
)
