# Fuzz targets of the parsers of untrusted input (docs/fuzzing.md). With
# KPNSLAM_FUZZ=ON (the `fuzz` preset: clang, ASan, UBSan) each links
# libFuzzer; in every other build each links fuzz_driver.cpp instead and
# replays its checked-in corpus (corpus/<name>/: seeds and every input a
# fuzzing run found) as a test, so that what was fixed stays fixed.
function(kpnslam_add_fuzzer name)
    cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
    set(target fuzz_${name})
    add_executable(${target} fuzz_${name}.cpp)
    target_link_libraries(${target} PRIVATE ${F_LIBS} kpnslam::warnings)
    if(KPNSLAM_FUZZ)
        target_link_options(${target} PRIVATE -fsanitize=fuzzer)
    else()
        target_sources(${target} PRIVATE fuzz_driver.cpp)
        add_test(NAME fuzz_corpus.${name} COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
        set_tests_properties(fuzz_corpus.${name} PROPERTIES LABELS unit TIMEOUT 120)
    endif()
endfunction()

kpnslam_add_fuzzer(topology LIBS kpn::kpn)
if(KPNSLAM_BUILD_SLAM)
    kpnslam_add_fuzzer(map_file LIBS slam::slam)
    target_include_directories(fuzz_map_file PRIVATE ${CMAKE_SOURCE_DIR}/tests/slam/data)
    kpnslam_add_fuzzer(vocabulary LIBS slam::slam)
    target_include_directories(fuzz_vocabulary PRIVATE ${CMAKE_SOURCE_DIR}/slam/src/vocab)
    kpnslam_add_fuzzer(dataset_files LIBS slam::slam)
endif()
if(TARGET daemon_core)
    kpnslam_add_fuzzer(daemon_config LIBS daemon_core)
    kpnslam_add_fuzzer(control_request LIBS daemon_core)
    kpnslam_add_fuzzer(camera_input LIBS daemon_core)
endif()
