# kpnslam_add_test(<name> SOURCES <files...> LIBS <targets...> LABELS <labels...>
#                  [TIMEOUT <seconds>] [RUN_SERIAL])
# One GoogleTest executable, each TEST registered with ctest by
# gtest_discover_tests, labelled (unit, integration, dataset, qemu) and given
# KPNSLAM_DATA so dataset tests find ../shared/data or skip with a message.
find_package(GTest REQUIRED)
include(GoogleTest)

function(kpnslam_add_test name)
    cmake_parse_arguments(T "RUN_SERIAL" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
    if(NOT T_TIMEOUT)
        set(T_TIMEOUT 300)
    endif()
    if(NOT T_LABELS)
        set(T_LABELS unit)
    endif()
    add_executable(${name} ${T_SOURCES})
    target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main
                          kpnslam::warnings)
    target_compile_definitions(${name} PRIVATE
        KPNSLAM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    # Helpers every suite may use (temp_dir.h).
    target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/common)
    gtest_discover_tests(${name}
        DISCOVERY_TIMEOUT 60
        PROPERTIES
            LABELS "${T_LABELS}"
            TIMEOUT ${T_TIMEOUT}
            RUN_SERIAL ${T_RUN_SERIAL}
            ENVIRONMENT "KPNSLAM_DATA=${KPNSLAM_DATA_DIR};KPNSLAM_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endfunction()

# kpnslam_add_benchmark(<name> SOURCES <files...> LIBS <targets...>
#                       [INCLUDES <dirs...>])
# A Google Benchmark executable (a micro benchmark, not a test: ctest does
# not run it), built when KPNSLAM_BUILD_BENCHMARKS is on, with the helpers
# of tests/common (bench_main.h) and KPNSLAM_DATA_DIR for those that read
# a sequence.
function(kpnslam_add_benchmark name)
    if(NOT KPNSLAM_BUILD_BENCHMARKS)
        return()
    endif()
    cmake_parse_arguments(B "" "" "SOURCES;LIBS;INCLUDES" ${ARGN})
    find_package(benchmark REQUIRED)
    add_executable(${name} ${B_SOURCES})
    target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/common ${B_INCLUDES})
    target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark kpnslam::warnings)
    target_compile_definitions(${name} PRIVATE KPNSLAM_DATA_DIR="${KPNSLAM_DATA_DIR}")
endfunction()
