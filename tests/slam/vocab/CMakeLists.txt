kpnslam_add_test(test_slam_vocab
    SOURCES
        vocab_test_support.cpp
        bow_vector_test.cpp
        vocabulary_test.cpp
        vocabulary_file_test.cpp
        vocabulary_trainer_test.cpp
        shipped_vocabulary_test.cpp
        keyframe_database_test.cpp
        bow_matcher_test.cpp
    LIBS slam::slam slam_vocab_tooling
    LABELS unit)

kpnslam_add_test(test_slam_vocab_dataset
    SOURCES
        vocab_test_support.cpp
        place_recognition_dataset_test.cpp
    LIBS slam::slam slam_vocab_tooling
    LABELS dataset)
