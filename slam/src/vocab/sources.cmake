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

# Where tools look for the shipped vocabulary when none is named: installed
# under /etc/kpnslam/vocab, else the source tree (build trees, tests).
target_sources(slam PRIVATE ${CMAKE_CURRENT_LIST_DIR}/default_vocabulary.cpp)
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/default_vocabulary.cpp PROPERTIES COMPILE_DEFINITIONS
    "KPNSLAM_VOCAB_INSTALLED=\"${CMAKE_INSTALL_FULL_SYSCONFDIR}/kpnslam/vocab/orb_vocab.kvoc\";KPNSLAM_VOCAB_SOURCE=\"${PROJECT_SOURCE_DIR}/config/vocab/orb_vocab.kvoc\"")
