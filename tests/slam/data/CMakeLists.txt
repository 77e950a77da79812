kpnslam_add_test(test_slam_data SOURCES map_test.cpp map_file_test.cpp LIBS slam::slam LABELS unit)

# Micro benchmark: ./bench_map [--benchmark_filter=...]
kpnslam_add_benchmark(bench_map SOURCES bench_map.cpp LIBS slam::slam)
