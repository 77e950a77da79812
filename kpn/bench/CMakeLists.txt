# kpn-bench: channel throughput and hand-off latency beside
# boost::lockfree::spsc_queue, measured in the same run. Not a test.
find_package(benchmark REQUIRED)
find_package(Boost 1.74 REQUIRED)
add_executable(kpn-bench channel_bench.cpp bench_pairs.cpp)
target_link_libraries(kpn-bench PRIVATE kpn::kpn benchmark::benchmark Boost::headers kpnslam::warnings)
set_target_properties(kpn-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/..)
