kpnslam_add_test(test_kpn_log SOURCES log_test.cpp LIBS kpn::kpn LABELS unit)
kpnslam_add_test(test_kpn_channel SOURCES channel_test.cpp LIBS kpn::kpn LABELS unit)
kpnslam_add_test(test_kpn_graph SOURCES graph_test.cpp LIBS kpn::kpn LABELS unit)
kpnslam_add_test(test_kpn_replication SOURCES replication_test.cpp LIBS kpn::kpn LABELS unit)
kpnslam_add_test(test_kpn_mapping SOURCES mapping_test.cpp LIBS kpn::kpn LABELS unit)
kpnslam_add_test(test_kpn_topology SOURCES topology_test.cpp LIBS kpn::kpn LABELS unit)
find_package(nlohmann_json 3 REQUIRED)
kpnslam_add_test(test_kpn_monitor SOURCES monitor_test.cpp
                 LIBS kpn::kpn nlohmann_json::nlohmann_json LABELS unit)
